#include "evg/evidence/consistency.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "evg/core/error.hpp"

namespace evg::mapper {
namespace {

GridSpec line_grid() {
  GridSpec s;
  s.dims = CellIndex(200, 16, 16);
  s.cell_size = 0.02;
  s.origin = Vec3(0, -0.16, -0.16);
  return s;
}

// A ray along +x through cell centres with one sure peak at `range`.
EvidenceRay ray_to(double range) {
  EvidenceRay ray;
  ray.origin_world = Vec3(0.01, 0.01, 0.01);
  ray.direction_world = Vec3::UnitX();
  ray.tan_half_angle = 1.0 / 554.0;
  ray.peaks = {{range, 1.0, 0.02}};
  ray.t_begin = 0.15;
  ray.t_end = range + 0.08;
  return ray;
}

// The first pass's grid: log-odds `value` in the cells whose x lies in [x0, x1).
DenseGrid<float> first_pass_with(double x0, double x1, float value, float elsewhere = 1.0f) {
  DenseGrid<float> g(line_grid(), elsewhere);
  for (int i = 0; i < 200; ++i) {
    const double x = (i + 0.5) * 0.02;
    if (x < x0 || x >= x1) continue;
    for (int j = 0; j < 16; ++j)
      for (int k = 0; k < 16; ++k) g.at(CellIndex(i, j, k)) = value;
  }
  return g;
}

std::size_t negative_cells(const EvidenceRay& ray, const SensorModel& m) {
  std::vector<CellEvidence> ev;
  rasterise_cone(ray, m, line_grid(), ev);
  return std::count_if(ev.begin(), ev.end(), [](const CellEvidence& e) { return e.log_odds < 0; });
}

TEST(Consistency, DropsARayWhosePeakLiesInSeenFreeSpace) {
  const SensorModel m;
  EvidenceRay ray = ray_to(2.0);
  EXPECT_EQ(check_consistency(first_pass_with(1.9, 2.1, -3.0f), m, ray), RayConsistency::kDropped);
  EXPECT_TRUE(ray.empty());
}

TEST(Consistency, AnUnconfirmedPeakKeepsItsOccupiedEvidenceButCarvesNothing) {
  const SensorModel m;
  EvidenceRay ray = ray_to(2.0);
  ASSERT_GT(negative_cells(ray, m), 0u);
  // the first pass holds the ray's own peak plus a little from the others
  const double own = backbone_at(ray, 2.0, m).occupied;
  const float weak =
      float(own + 0.5 * (m.consistency_free_log_odds + m.consistency_confirm_log_odds));
  EXPECT_EQ(check_consistency(first_pass_with(1.9, 2.1, weak, 0.0f), m, ray),
            RayConsistency::kUnconfirmed);
  EXPECT_FALSE(ray.empty());
  EXPECT_EQ(negative_cells(ray, m), 0u);
  std::vector<CellEvidence> ev;
  rasterise_cone(ray, m, line_grid(), ev);
  EXPECT_FALSE(ev.empty());  // the occupied peak is still there
}

TEST(Consistency, EmptyEvidenceStopsAtASurfaceTheViewsAgreeOn) {
  const SensorModel m;
  EvidenceRay ray = ray_to(3.0);
  // A confident surface at x = 1.50-1.52 in front of the peak; free space elsewhere on the
  // way, the peak's own cells confirmed.
  DenseGrid<float> g = first_pass_with(0.0, 4.0, -0.2f);
  for (int j = 0; j < 16; ++j)
    for (int k = 0; k < 16; ++k) {
      g.at(CellIndex(75, j, k)) = 4.0f;
      for (int i = 145; i <= 155; ++i) g.at(CellIndex(i, j, k)) = 4.0f;  // confirmed
    }
  ASSERT_EQ(check_consistency(g, m, ray), RayConsistency::kTruncated);
  EXPECT_NEAR(ray.empty_end, 1.50 - 0.01, 0.011);  // where the axis enters that cell
  std::vector<CellEvidence> ev;
  rasterise_cone(ray, m, line_grid(), ev);
  const GridSpec spec = line_grid();
  bool carved_before = false;
  for (const CellEvidence& e : ev) {
    const double x = spec.origin.x() + (e.cell % 200 + 0.5) * spec.cell_size;
    if (e.log_odds < 0 && x < 1.4) carved_before = true;
    if (x > 1.52 && x < 2.8) EXPECT_GE(e.log_odds, 0.0f) << "carved behind the surface at " << x;
  }
  EXPECT_TRUE(carved_before);
}

TEST(Consistency, KeepsAConfirmedRayOnAClearLineOfSight) {
  const SensorModel m;
  EvidenceRay ray = ray_to(2.0);
  DenseGrid<float> g = first_pass_with(0.0, 1.98, -2.0f, 4.0f);
  EXPECT_EQ(check_consistency(g, m, ray), RayConsistency::kKept);
  EXPECT_EQ(ray.empty_end, std::numeric_limits<double>::infinity());
}

TEST(Consistency, KeepsARayWhosePeakLiesOutsideTheGrid) {
  const SensorModel m;
  EvidenceRay ray = ray_to(5.0);  // the grid ends at x = 4
  EXPECT_EQ(check_consistency(first_pass_with(0.0, 4.0, -3.0f), m, ray), RayConsistency::kKept);
  // but its empty evidence still stops at a surface inside the grid
  EXPECT_EQ(check_consistency(first_pass_with(2.0, 2.02, 4.0f, -3.0f), m, ray),
            RayConsistency::kTruncated);
}

TEST(ContestedCells, SupportKeepsACellFromFreeAndSaturates) {
  DenseGrid<float> g(line_grid(), 0.0f);
  DenseGrid<std::uint8_t> support(line_grid(), 0);
  // Cell 3 is hit twice (+0.3) and carved five times (-0.4); cell 4 only carved.
  std::vector<CellEvidence> ev = {{3, 0.3f}, {3, 0.3f}, {4, -0.4f}};
  for (int n = 0; n < 5; ++n) ev.push_back({3, -0.4f});
  for (int n = 0; n < 40; ++n) ev.push_back({5, 1.0f});
  apply_evidence(g, ev, 8.0f, &support);
  EXPECT_FLOAT_EQ(g[3], -1.4f);
  EXPECT_EQ(support[3], std::uint8_t(2 * std::lround(0.3 * kSupportSteps)));
  EXPECT_EQ(support[4], 0);
  EXPECT_EQ(support[5], 255);  // saturated, not wrapped
  EXPECT_EQ(keep_contested_cells(g, support, 0.5), 1u);
  EXPECT_EQ(g[3], 0.0f);
  EXPECT_FLOAT_EQ(g[4], -0.4f);
  EXPECT_FLOAT_EQ(g[5], 8.0f);
  GridSpec small = line_grid();
  small.dims = CellIndex(8, 8, 8);
  DenseGrid<std::uint8_t> other(small, 0);
  EXPECT_THROW((void)keep_contested_cells(g, other, 0.5), ShapeError);
}

TEST(ContestedCells, ASupportBelowTheThresholdLeavesTheCellFree) {
  DenseGrid<float> g(line_grid(), 0.0f);
  DenseGrid<std::uint8_t> support(line_grid(), 0);
  apply_evidence(g, {{7, 0.05f}, {7, -2.0f}}, 8.0f, &support);
  EXPECT_EQ(keep_contested_cells(g, support, 0.5), 0u);
  EXPECT_FLOAT_EQ(g[7], -1.95f);
}

}  // namespace
}  // namespace evg::mapper
