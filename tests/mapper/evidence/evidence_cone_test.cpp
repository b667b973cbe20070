#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "evg/core/error.hpp"
#include "evg/evidence/evidence.hpp"
#include "evidence_reference.hpp"

namespace evg::mapper {
namespace {

GridSpec test_grid() {
  GridSpec s;
  s.dims = CellIndex(160, 96, 64);
  s.cell_size = 0.02;
  s.origin = Vec3(-0.4, -0.96, 0.0);
  return s;
}

// A ray from `o` along `d` whose range is certainly `r`.
EvidenceRay certain_ray(const Vec3& o, const Vec3& d, double r, const SensorModel& m) {
  RangedFeature f;
  f.origin_world = o;
  f.direction_world = d;
  f.ranges = {float(r)};
  f.costs = {0.0f};
  f.best = 0;
  return make_evidence_ray(f, {1.0}, RayGeometry{554.0, 0.12}, m);
}

std::map<std::uint32_t, float> as_map(const std::vector<CellEvidence>& v) {
  std::map<std::uint32_t, float> out;
  for (const auto& e : v) {
    EXPECT_EQ(out.count(e.cell), 0u) << "cell " << e.cell << " emitted twice";
    out[e.cell] = e.log_odds;
  }
  return out;
}

TEST(EvidenceCone, OccupiedAtThePeakEmptyBeforeNothingBeyond) {
  const SensorModel m;
  const GridSpec spec = test_grid();
  const Vec3 o(0.01, 0.01, 0.61);  // a cell centre: the axis runs along cell centres
  const EvidenceRay ray = certain_ray(o, Vec3::UnitX(), 2.0, m);
  std::vector<CellEvidence> ev;
  rasterise_cone(ray, m, spec, ev);
  const auto cells = as_map(ev);
  auto at = [&](double t) {
    const auto it = cells.find(std::uint32_t(spec.linear(spec.cell_of(o + t * Vec3::UnitX()))));
    return it == cells.end() ? 0.0f : it->second;
  };
  const double sigma = std::max(m.range_sigma_min_m, m.range_sigma_px * 4.0 / (554.0 * 0.12));
  const double peak =
      m.occupied_weight * std::pow(m.range_sigma_min_m / sigma, m.occupied_sharpness);
  const double empty = m.empty_weight * std::pow(m.range_sigma_min_m / sigma, m.empty_sharpness);
  EXPECT_NEAR(at(2.0), peak - empty * 0.5 * std::erfc(m.empty_margin_sigmas / std::sqrt(2.0)),
              0.02 * peak);
  EXPECT_NEAR(at(1.0), -empty, 1e-3);
  EXPECT_NEAR(at(0.3), -empty, 1e-3);
  EXPECT_EQ(at(0.1), 0.0f);  // inside min_range_m
  EXPECT_EQ(at(2.0 + 5 * sigma), 0.0f);
  // The peak is the maximum along the axis.
  float best = -1e9f;
  double best_t = 0;
  for (double t = 0.2; t < 2.6; t += 0.02)
    if (at(t) > best) best = at(t), best_t = t;
  EXPECT_NEAR(best_t, 2.0, 0.021);
}

TEST(EvidenceCone, FastMatchesReferenceOnRandomRays) {
  const GridSpec spec = test_grid();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SensorModel m;
  m.cone_half_width_px = 6.0;  // wide enough to exercise the cross-section
  m.min_uniqueness = 0.0;      // the curves below are flat: keep them
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 o(0.3 + 0.3 * u(rng), 0.2 * u(rng), 0.6 + 0.2 * u(rng));
    Vec3 d(1.0, 0.8 * u(rng), 0.5 * u(rng));
    if (trial % 3 == 1) d = Vec3(0.6 * u(rng), 1.0, 0.4 * u(rng)) * (u(rng) < 0 ? -1 : 1);
    RangedFeature f;
    f.origin_world = o;
    f.direction_world = d.normalized();
    for (int k = 0; k < 40; ++k) f.ranges.push_back(0.3f + 0.05f * k);
    f.costs.assign(40, 1.0f);
    f.best = 0;
    std::vector<double> p(40, 0.0);
    p[10 + trial % 20] = 0.7;
    p[30] = 0.3;
    EvidenceRay ray = make_evidence_ray(f, p, RayGeometry{554.0, 0.12}, m);
    ASSERT_FALSE(ray.empty());
    // As made, then with its empty evidence stopped (as the consistency pass does): at the
    // start (no empty evidence), a third of the way, just before the first peak.
    for (const double cut : {2.0, 0.0, 0.33, 0.9}) {
      if (cut <= 1.0) ray.empty_end = ray.t_begin + cut * (ray.peaks.front().range - ray.t_begin);
      std::vector<CellEvidence> fast, ref;
      rasterise_cone(ray, m, spec, fast);
      rasterise_cone_reference(ray, m, spec, ref);
      const auto a = as_map(fast), b = as_map(ref);
      if (cut > 1.0) ASSERT_GT(b.size(), 50u);
      for (const auto& [cell, v] : b) {
        const auto it = a.find(cell);
        const float got = it == a.end() ? 0.0f : it->second;
        EXPECT_NEAR(got, v, 1e-2 * m.occupied_weight)
            << "trial " << trial << " cut " << cut << " cell " << cell;
      }
      for (const auto& [cell, v] : a)
        EXPECT_TRUE(b.count(cell) || std::abs(v) < 1e-2 * m.occupied_weight)
            << "trial " << trial << " cut " << cut << " cell " << cell << " value " << v;
    }
  }
}

TEST(EvidenceCone, UnsureRangeSpreadsTheOccupiedEvidence) {
  const SensorModel m;
  const GridSpec spec = test_grid();
  const Vec3 o(0.01, 0.01, 0.61);
  RangedFeature f;
  f.origin_world = o;
  f.direction_world = Vec3::UnitX();
  f.ranges = {1.0f, 1.5f, 2.0f};
  f.costs = {0, 0, 0};
  f.best = 1;
  std::vector<CellEvidence> sure, unsure;
  rasterise_cone(make_evidence_ray(f, {0, 1, 0}, {554, 0.12}, m), m, spec, sure);
  rasterise_cone(make_evidence_ray(f, {1 / 3., 1 / 3., 1 / 3.}, {554, 0.12}, m), m, spec, unsure);
  const auto a = as_map(sure), b = as_map(unsure);
  const auto c15 = std::uint32_t(spec.linear(spec.cell_of(o + 1.5 * Vec3::UnitX())));
  const auto c12 = std::uint32_t(spec.linear(spec.cell_of(o + 1.2 * Vec3::UnitX())));
  EXPECT_GT(a.at(c15), b.at(c15));
  EXPECT_LT(a.at(c12), b.at(c12));  // surely empty in front of the sure peak, less so if unsure
}

TEST(EvidenceCone, SkipsFarAndUnsureRays) {
  SensorModel m;
  RangedFeature f;
  f.ranges = {1.0f, 9.0f};
  f.costs = {1, 0};
  f.best = 1;
  EXPECT_TRUE(make_evidence_ray(f, {0.1, 0.9}, {554, 0.12}, m).empty());  // beyond max_range_m
  m.min_peak_probability = 0.95;
  EXPECT_TRUE(make_evidence_ray(f, {0.9, 0.1}, {554, 0.12}, m).empty());
  EXPECT_FALSE(make_evidence_ray(f, {0.96, 0.04}, {554, 0.12}, m).empty());
}

// A curve with a dip at `best` (cost 100) and a second dip of cost `second` at index 8.
RangedFeature two_dip_curve(int best, float second) {
  RangedFeature f;
  f.direction_world = Vec3::UnitX();
  for (int k = 0; k < 12; ++k) {
    f.ranges.push_back(0.5f + 0.1f * k);
    f.costs.push_back(1000.0f);
  }
  f.costs[best] = 100.0f;
  f.costs[best + 1] = 101.0f;  // the best dip's own flank does not count as a rival
  f.costs[8] = second;
  f.best = best;
  return f;
}

TEST(EvidenceCone, UniquenessComparesTheBestDipWithTheRunnerUp) {
  EXPECT_NEAR(uniqueness(two_dip_curve(2, 150.0f)), 0.5, 1e-6);
  EXPECT_NEAR(uniqueness(two_dip_curve(2, 100.0f)), 0.0, 1e-6);
  EXPECT_NEAR(uniqueness(two_dip_curve(6, 1000.0f)), 9.0, 1e-6);  // index 8 is its own flank
  RangedFeature none = two_dip_curve(2, 150.0f);
  none.best = -1;
  EXPECT_EQ(uniqueness(none), 0.0);
}

TEST(EvidenceCone, SkipsAmbiguousCurves) {
  SensorModel m;
  m.min_uniqueness = 0.2;
  const std::vector<double> p = [] {
    std::vector<double> v(12, 0.0);
    v[2] = 1.0;
    return v;
  }();
  EXPECT_TRUE(make_evidence_ray(two_dip_curve(2, 110.0f), p, {554, 0.12}, m).empty());
  EXPECT_FALSE(make_evidence_ray(two_dip_curve(2, 130.0f), p, {554, 0.12}, m).empty());
  m.min_uniqueness = 0.0;  // off
  EXPECT_FALSE(make_evidence_ray(two_dip_curve(2, 100.0f), p, {554, 0.12}, m).empty());
}

TEST(EvidenceCone, EmptyEvidenceOfAnUncertainPeakIsWeaker) {
  SensorModel m;
  m.empty_sharpness = 1.0;
  const Vec3 o(0.01, 0.01, 0.61);
  const double near_sigma = m.range_sigma_min_m, far_r = 3.0;
  const double far_sigma = m.range_sigma_px * far_r * far_r / (554.0 * 0.12);
  EXPECT_NEAR(backbone_at(certain_ray(o, Vec3::UnitX(), 1.0, m), 0.5, m).empty,
              m.empty_weight * m.range_sigma_min_m / near_sigma, 1e-6);
  EXPECT_NEAR(backbone_at(certain_ray(o, Vec3::UnitX(), far_r, m), 0.5, m).empty,
              m.empty_weight * m.range_sigma_min_m / far_sigma, 1e-6);
}

TEST(EvidenceCone, NarrowEmptyPartSparesNeighbouringCells) {
  SensorModel m;
  m.min_half_width_cells = 0.75;  // the occupied part reaches one cell beside the axis
  m.empty_min_half_width_cells = 0.0;
  m.lateral_edge_cells = 0.5;
  const GridSpec spec = test_grid();
  const Vec3 o(0.01, 0.01, 0.61);  // the axis runs along cell centres
  std::vector<CellEvidence> ev;
  rasterise_cone(certain_ray(o, Vec3::UnitX(), 1.0, m), m, spec, ev);
  const auto cells = as_map(ev);
  auto at = [&](const Vec3& p) {
    const auto it = cells.find(std::uint32_t(spec.linear(spec.cell_of(p))));
    return it == cells.end() ? 0.0f : it->second;
  };
  EXPECT_LT(at(o + Vec3(0.5, 0, 0)), -0.9 * m.empty_weight);  // on the axis: carved
  EXPECT_EQ(at(o + Vec3(0.5, 0.02, 0)), 0.0f);  // one cell beside it, before the peak: spared
  EXPECT_GT(at(o + Vec3(1.0, 0.02, 0)), 0.0f);  // the occupied part keeps its width
  m.empty_min_half_width_cells = m.min_half_width_cells;
  ev.clear();
  rasterise_cone(certain_ray(o, Vec3::UnitX(), 1.0, m), m, spec, ev);
  EXPECT_LT(as_map(ev)[std::uint32_t(spec.linear(spec.cell_of(o + Vec3(0.5, 0.02, 0))))], 0.0f);
}

TEST(EvidenceCone, ApplyClampsCells) {
  DenseGrid<float> g(test_grid());
  std::vector<CellEvidence> ev(20, CellEvidence{5, 1.0f});
  ev.push_back({6, -30.0f});
  apply_evidence(g, ev, 8.0f);
  EXPECT_EQ(g[5], 8.0f);
  EXPECT_EQ(g[6], -8.0f);
}

TEST(EvidenceCone, RayGeometryNeedsTwoCameras) {
  Rig rig = make_equilateral_rig(EquilateralRigParams());
  const auto g = ray_geometry(rig);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_NEAR(g[0].baseline_m, 0.12, 1e-9);
  rig.cameras.resize(1);
  EXPECT_THROW((void)ray_geometry(rig), ShapeError);
}

}  // namespace
}  // namespace evg::mapper
