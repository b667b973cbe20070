// mark_observed(): synthetic depth images of a plane, with known observed and hidden cells;
// the thinned fast path against the one-ray-per-pixel reference.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "evg/core/error.hpp"
#include "evg/core/grid_walk.hpp"
#include "evg/sim/truth.hpp"
#include "truth_detail.hpp"

namespace evg::sim {
namespace {

const Vec3 kCamera(0.2, 1.6, 0.8);

// Looking along world +x: optical x (right) = world -y, optical y (down) = world -z.
Pose camera_pose() {
  Pose T = Pose::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = kCamera;
  return T;
}

GridSpec grid() {
  GridSpec g;
  g.dims = CellIndex(64, 64, 32);
  g.cell_size = 0.05;
  return g;
}

ImageF plane_depth(const CameraModel& m, double z) {
  return ImageF(m.width, m.height, 1, float(z));
}

struct CornerSummary {
  bool all_in_view = true;
  double z_min = 1e30, z_max = -1e30, range_min = 1e30;
};

CornerSummary corners(const GridSpec& g, const CellIndex& c, const CameraModel& m) {
  CornerSummary s;
  const Pose T_camera_world = camera_pose().inverse();
  for (int n = 0; n < 8; ++n) {
    const Vec3 p =
        g.origin + (c + CellIndex(n & 1, (n >> 1) & 1, (n >> 2) & 1)).cast<double>() * g.cell_size;
    const Vec3 p_camera = T_camera_world * p;
    s.z_min = std::min(s.z_min, p_camera.z());
    s.z_max = std::max(s.z_max, p_camera.z());
    s.range_min = std::min(s.range_min, p_camera.norm());
    const auto px = m.project(p_camera);
    s.all_in_view = s.all_in_view && px && m.in_image(*px, 1.0);
  }
  return s;
}

bool observed(const DenseGrid<std::uint8_t>& f, std::size_t n) {
  return (f[n] & kTruthObserved) != 0;
}

TEST(TruthObserved, CellsInFrontOfAPlaneAreSeenAndCellsBehindAreNot) {
  const CameraModel m = CameraModel::ideal(160, 120, 60.0 * M_PI / 180.0);
  for (const bool reference : {false, true}) {
    DenseGrid<std::uint8_t> flags(grid(), 0);
    const double D = 2.0;
    if (reference)
      (void)mark_observed_reference(flags, m, camera_pose(), plane_depth(m, D), ObservedParams{});
    else
      mark_observed(flags, m, camera_pose(), plane_depth(m, D));
    std::size_t seen = 0, hidden = 0;
    for (std::size_t n = 0; n < flags.size(); ++n) {
      const CornerSummary s = corners(flags.spec(), flags.spec().cell_of_linear(n), m);
      if (s.all_in_view && s.z_min > 0.05 && s.z_max < D - 0.01) {
        ASSERT_TRUE(observed(flags, n)) << flags.spec().cell_of_linear(n).transpose();
        ++seen;
      }
      if (s.z_min > D + 0.01 || s.z_max < 0) {
        ASSERT_FALSE(observed(flags, n)) << flags.spec().cell_of_linear(n).transpose();
        ++hidden;
      }
    }
    EXPECT_GT(seen, 5000u);
    EXPECT_GT(hidden, 5000u);
    // The hit cells: the plane x = 2.2 seen along the optical axis.
    EXPECT_TRUE(flags.at(flags.spec().cell_of(kCamera + Vec3(2.0, 0, 0))) & kTruthObserved);
  }
}

TEST(TruthObserved, RaysWithoutAHitStopAtTheMaximumRange) {
  const CameraModel m = CameraModel::ideal(160, 120, 60.0 * M_PI / 180.0);
  DenseGrid<std::uint8_t> flags(grid(), 0);
  mark_observed(flags, m, camera_pose(), plane_depth(m, 0.0), 1.0);
  std::size_t seen = 0;
  for (std::size_t n = 0; n < flags.size(); ++n) {
    const CornerSummary s = corners(flags.spec(), flags.spec().cell_of_linear(n), m);
    if (s.range_min > 1.0 + 1e-6) {
      ASSERT_FALSE(observed(flags, n));
    }
    seen += observed(flags, n);
  }
  EXPECT_GT(seen, 500u);
}

// Every cell the thinned path marks lies on a pixel's ray before its end, so the reference
// marks it too; and it leaves no reference cell without a marked neighbour.
TEST(TruthObserved, FastPathIsInsideTheReferenceAndCloseToIt) {
  CameraModel m = CameraModel::ideal(160, 120, 60.0 * M_PI / 180.0);
  m.k1 = -0.05;
  ImageF depth = plane_depth(m, 2.4);
  for (int v = 0; v < m.height; ++v)
    for (int u = m.width / 2; u < m.width; ++u) depth.at(u, v) = v < 30 ? 0.0f : 1.1f;  // a step
  DenseGrid<std::uint8_t> fast(grid(), 0), ref(grid(), 0);
  const ObservedStats fast_stats = mark_observed(fast, m, camera_pose(), depth, ObservedParams{});
  const ObservedStats ref_stats =
      mark_observed_reference(ref, m, camera_pose(), depth, ObservedParams{});
  EXPECT_LT(fast_stats.cell_visits, ref_stats.cell_visits / 2);
  const GridSpec& g = fast.spec();
  std::size_t marked = 0;
  for (std::size_t n = 0; n < fast.size(); ++n) {
    if (observed(fast, n)) {
      ASSERT_TRUE(observed(ref, n)) << g.cell_of_linear(n).transpose();
    }
    if (!observed(ref, n) || observed(fast, n)) continue;
    const CellIndex c = g.cell_of_linear(n);
    bool neighbour = false;
    for (int d = 0; d < 27 && !neighbour; ++d) {
      const CellIndex q = c + CellIndex(d % 3 - 1, (d / 3) % 3 - 1, d / 9 - 1);
      neighbour = g.contains(q) && observed(fast, g.linear(q));
    }
    ASSERT_TRUE(neighbour) << c.transpose();
    ++marked;
  }
  EXPECT_LT(marked, std::size_t(0.05 * double(ref_stats.cell_visits)));
}

TEST(TruthObserved, LinearWalkVisitsWhatWalkSegmentVisits) {
  GridSpec g = grid();
  g.origin = Vec3(-0.3, 0.1, -0.2);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 3.7);
  for (int trial = 0; trial < 3000; ++trial) {
    Vec3 a(u(rng), u(rng), u(rng) * 0.5), b(u(rng), u(rng), u(rng) * 0.5);
    if (trial % 5 == 0) b[trial % 3] = a[trial % 3];                 // axis-parallel
    if (trial % 7 == 0) a = g.origin + Vec3(1, 2, 3) * g.cell_size;  // from a cell corner
    std::vector<std::size_t> plain, linear;
    walk_segment(g, a, b, [&](const CellIndex& c, double, double) {
      plain.push_back(g.linear(c));
      return true;
    });
    const int n =
        truth_detail::walk_segment_linear(g, a, b, [&](std::size_t i) { linear.push_back(i); });
    ASSERT_EQ(plain, linear) << "trial " << trial;
    ASSERT_EQ(std::size_t(n), linear.size());
  }
}

TEST(TruthObserved, WritesOnlyTheObservedBitAndIsRepeatable) {
  const CameraModel m = CameraModel::ideal(80, 60, 60.0 * M_PI / 180.0);
  DenseGrid<std::uint8_t> a(grid(), 0), b(grid(), 0);
  for (std::size_t n = 0; n < a.size(); n += 3) a[n] = b[n] = kTruthOccupied;
  mark_observed(a, m, camera_pose(), plane_depth(m, 1.5));
  mark_observed(b, m, camera_pose(), plane_depth(m, 1.5));
  for (std::size_t n = 0; n < a.size(); ++n) {
    ASSERT_EQ(a[n], b[n]);
    ASSERT_EQ((a[n] & kTruthOccupied) != 0, n % 3 == 0);
  }
}

TEST(TruthObserved, BadInputIsNamed) {
  const CameraModel m = CameraModel::ideal(80, 60, 1.0);
  DenseGrid<std::uint8_t> flags(grid(), 0);
  EXPECT_THROW(mark_observed(flags, m, camera_pose(), ImageF(40, 60, 1, 1.0f)), ShapeError);
  ImageF depth = plane_depth(m, 1.0);
  depth.at(3, 4) = NAN;
  try {
    mark_observed(flags, m, camera_pose(), depth);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "pixel (3, 4)");
  }
  ObservedParams bad;
  bad.ray_spacing_cells = 0;
  EXPECT_THROW((void)mark_observed(flags, m, camera_pose(), plane_depth(m, 1.0), bad), InputError);
}

}  // namespace
}  // namespace evg::sim
