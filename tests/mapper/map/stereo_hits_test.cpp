// The stereo hits and the hit map: known answers for where each ray's match lies, which rays
// are left out, and how a hit spreads over the cells around it.
#include "evg/map/stereo_hits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "evg/register/register.hpp"
#include "evg/testing/evidence_grid_synthetic.hpp"

namespace evg::mapper {
namespace {

// 20 x 20 x 10 cells of 10 cm from (-1, -1, 0).
GridSpec small_grid() { return GridSpec{{20, 20, 10}, 0.1, {-1, -1, 0}}; }

// A ray from `origin` along `direction` whose curve dips at `range` (flat neighbours: the
// parabola's vertex is the hypothesis itself) among hypotheses 0.1 m apart.
RangedFeature ray(const Vec3& origin, const Vec3& direction, double range) {
  RangedFeature f;
  f.origin_world = origin;
  f.direction_world = direction;
  for (int k = 1; k <= 100; ++k) {
    f.ranges.push_back(float(0.1 * k));
    f.costs.push_back(200.0f);
  }
  f.best = int(std::lround(range / 0.1)) - 1;
  f.costs[std::size_t(f.best)] = 2.0f;
  return f;
}

TEST(StereoHits, EachMappedRayGivesItsMatchAndOthersNone) {
  ViewRanges v;
  const Vec3 o(0, 0, 0.5);
  v.features.push_back(ray(o, Vec3(2, 0, 0), 0.5));  // not unit: the direction is normalised
  v.features.push_back(ray(o, Vec3(0, 1, 0), 0.1));  // nearer than min_range_m (0.15)
  v.features.push_back(ray(o, Vec3(0, -1, 0), 0.5));
  v.features.back().best = -1;                       // no match
  v.features.push_back(ray(o, Vec3(0, 0, 1), 0.8));  // outside the grid (z ends at 1.0 m)
  RangedFeature twin = ray(o, Vec3(0, 1, 0), 0.6);   // a rival dip as deep: not unique
  twin.costs[20] = 2.0f;
  v.features.push_back(twin);
  SensorModel m;
  m.max_range_m = 8;
  const std::vector<Vec3> hits = stereo_hits({v}, small_grid(), m);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR((hits[0] - Vec3(0.5, 0, 0.5)).norm(), 0.0, 1e-6);
  m.max_range_m = 0.4;  // beyond the maximum range
  EXPECT_TRUE(stereo_hits({v}, small_grid(), m).empty());
}

TEST(StereoHits, AHitAtACellCentreFillsThatCellAlone) {
  const GridSpec s = small_grid();
  const CellIndex c(7, 11, 3);
  const DenseGrid<float> g = hit_map(s, {s.centre(c), s.centre(c)});
  EXPECT_NEAR(g.at(c), std::log1p(2.0f), 1e-5);
  double total = 0;
  for (float v : g.values()) total += std::expm1(double(v));
  EXPECT_NEAR(total, 2.0, 1e-4);
}

TEST(StereoHits, AHitBetweenCentresSpreadsTrilinearly) {
  const GridSpec s = small_grid();
  const CellIndex c(4, 5, 6);
  // A quarter of the way to the next centre along x, half along y, on the centre's z.
  const Vec3 p = s.centre(c) + Vec3(0.025, 0.05, 0.0);
  const DenseGrid<float> g = hit_map(s, {p});
  auto sum_at = [&](int dx, int dy) { return std::expm1(double(g.at(c + CellIndex(dx, dy, 0)))); };
  EXPECT_NEAR(sum_at(0, 0), 0.75 * 0.5, 1e-5);
  EXPECT_NEAR(sum_at(1, 0), 0.25 * 0.5, 1e-5);
  EXPECT_NEAR(sum_at(0, 1), 0.75 * 0.5, 1e-5);
  EXPECT_NEAR(sum_at(1, 1), 0.25 * 0.5, 1e-5);
  EXPECT_NEAR(std::expm1(double(g.at(c + CellIndex(0, 0, 1)))), 0.0, 1e-6);
}

TEST(PointSamples, AreCappedSpreadAndDeterministic) {
  const GridSpec s = small_grid();
  std::vector<Vec3> points;
  // 400 points crowded into one corner block, 40 spread along a line, 5 outside the grid.
  for (int n = 0; n < 400; ++n) points.push_back(s.origin + Vec3::Constant(0.01 + 0.0005 * n));
  for (int n = 0; n < 40; ++n) points.push_back(Vec3(-0.95 + 0.045 * n, 0.3, 0.5));
  for (int n = 0; n < 5; ++n) points.push_back(Vec3(5, 5, 5));
  RegisterParams p;
  p.samples = 30;
  p.spread_cells = 2;
  p.residual = Residual::kOneMinusWorking;
  const PartialSamples a = prepare_point_samples(points, s, p);
  ASSERT_EQ(a.points.size(), 30u);
  ASSERT_EQ(a.target.size(), std::size_t(p.levels));
  for (const auto& t : a.target) EXPECT_EQ(t, std::vector<float>(30, 1.0f));
  // One per block per round (12 blocks, 2.5 rounds): the two crowded corner blocks hold 400 of
  // the 440 points but give at most 3 each; the line's 10 blocks give the rest.
  int corner = 0;
  for (const Vec3& q : a.points) corner += (q - s.origin).maxCoeff() < 0.3;
  EXPECT_LE(corner, 6);
  const PartialSamples b = prepare_point_samples(points, s, p);
  EXPECT_EQ(a.points, b.points);
  p.samples = 1000;  // all fit: every point inside the grid, in their order
  const PartialSamples all = prepare_point_samples(points, s, p);
  EXPECT_EQ(all.points.size(), 440u);
  EXPECT_EQ(all.points.front(), points.front());
}

std::vector<Vec3> surface_points(const GridSpec& spec, const Pose& T, double noise_m, unsigned seed,
                                 int per_face) {
  return test::surface_points(test::corner_room(), spec, T, noise_m, seed, per_face);
}

// Exact hits: the samples' ridge is the surface itself, apart from edges and corners, where
// the smoothed hit map of two faces meeting bends the ridge (measured: 2.5 mm worst case; with
// 5 mm of noise on every hit, 6.3 mm).
TEST(HitRegistration, RecoversAFiveCentimetreThreeDegreeMoveWithinThreeMillimetres) {
  const GridSpec spec = test::small_room_spec();
  const Pose move = test::corner_room_move();
  // Two independent draws: the partial's hits in its own frame, the working map's moved.
  const std::vector<Vec3> partial = surface_points(spec, Pose::Identity(), 0.0, 1, 3000);
  const std::vector<Vec3> working = surface_points(spec, move, 0.0, 2, 12000);
  RegisterParams params;
  params.residual = Residual::kOneMinusWorking;
  const PartialSamples samples = prepare_point_samples(partial, spec, params);
  ASSERT_GT(samples.points.size(), 5000u);
  const RegistrationTarget target(hit_map(spec, working), params);
  const RegisterResult r = register_samples(target, samples, Pose::Identity(), params);
  EXPECT_GT(worst_displacement(Pose::Identity(), move, partial), 0.08);
  EXPECT_LT(worst_displacement(r.T_working_partial, move, partial), 0.003);
  EXPECT_TRUE(r.weak.empty());
  // Hits scattered by 5 mm on both sides of every surface.
  const std::vector<Vec3> noisy = surface_points(spec, Pose::Identity(), 0.005, 3, 3000);
  const RegistrationTarget noisy_target(hit_map(spec, surface_points(spec, move, 0.005, 4, 12000)),
                                        params);
  const RegisterResult n = register_samples(
      noisy_target, prepare_point_samples(noisy, spec, params), Pose::Identity(), params);
  EXPECT_LT(worst_displacement(n.T_working_partial, move, partial), 0.008);
}

// Point to plane: exact hits end on the move whatever the faces' densities; with 5 mm of noise on
// every hit, within 1.5 mm.
}  // namespace
}  // namespace evg::mapper
