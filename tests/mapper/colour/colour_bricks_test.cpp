// The brick-skipping ray walk against the plain walk over the whole ray (first_cell_above).
#include "evg/colour/colour_bricks.hpp"

#include <gtest/gtest.h>

#include <random>

#include "evg/core/grid_walk.hpp"

namespace evg::mapper {
namespace {

/// Dims that are not multiples of the brick, sparse random cells and a few solid slabs.
DenseGrid<float> cluttered_grid(std::mt19937& rng) {
  GridSpec s;
  s.dims = CellIndex(37, 29, 21);
  s.cell_size = 0.05;
  s.origin = Vec3(-0.3, 0.2, -0.1);
  DenseGrid<float> g(s, -1.0f);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t n = 0; n < g.size(); ++n)
    if (u(rng) < 0.004f) g[n] = 2.0f;
  for (int k = 0; k < 21; ++k)
    for (int j = 0; j < 29; ++j) g.at(CellIndex(33, j, k)) = 1.0f;  // a wall near the far side
  for (int j = 0; j < 29; ++j)
    for (int i = 0; i < 37; ++i) g.at(CellIndex(i, j, 0)) = 1.0f;  // a floor
  return g;
}

Vec3 random_direction(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 d(n(rng), n(rng), n(rng));
  if (rng() % 8 == 0) d[rng() % 3] = 0.0;  // rays parallel to a cell face
  return d.normalized();
}

TEST(OpaqueBricks, SameFirstCellAsThePlainWalk) {
  std::mt19937 rng(11);
  const DenseGrid<float> g = cluttered_grid(rng);
  const OpaqueBricks bricks(g, 0.5f);
  const Vec3 lo = g.spec().origin, span = g.spec().max_corner() - lo;
  std::uniform_real_distribution<double> u(-0.2, 1.2);  // some origins outside the grid
  int same = 0, hits = 0;
  const int rays = 20000;
  for (int r = 0; r < rays; ++r) {
    const Vec3 o = lo + Vec3(u(rng) * span.x(), u(rng) * span.y(), u(rng) * span.z());
    const Vec3 d = random_direction(rng);
    const double near_m = (r % 3) * 0.07, max_m = 0.3 + (r % 5) * 0.6;
    double t_enter = -1;
    const std::int64_t fast = bricks.first_opaque(o, d, near_m, max_m, &t_enter);
    const std::int64_t plain = first_cell_above(g, o, d, near_m, max_m, 0.5f);
    same += fast == plain;
    if (fast < 0) continue;
    ++hits;
    ASSERT_GT(g[std::size_t(fast)], 0.5f);
    const Vec3 centre = g.spec().centre(g.spec().cell_of_linear(std::size_t(fast)));
    EXPECT_LT((o + d * t_enter - centre).lpNorm<Eigen::Infinity>(), 0.5 * 0.05 + 1e-6);
  }
  EXPECT_GT(hits, rays / 8);
  EXPECT_GE(same, rays - 2);  // a tie at a brick corner may pick the other cell
}

TEST(OpaqueBricks, EmptyGridAndThresholdIsStrict) {
  GridSpec s;
  s.dims = CellIndex(16, 16, 16);
  s.cell_size = 0.1;
  DenseGrid<float> g(s, 0.5f);
  const OpaqueBricks at_threshold(g, 0.5f);  // opaque means strictly above
  EXPECT_EQ(at_threshold.first_opaque(Vec3(0.05, 0.05, 0.05), Vec3(1, 0, 0), 0.0, 10.0), -1);
  const OpaqueBricks below(g, 0.4f);
  EXPECT_EQ(below.first_opaque(Vec3(0.05, 0.05, 0.05), Vec3(1, 0, 0), 0.0, 10.0), 0);
  // Nearer than near_m is skipped: the first cell counted is the one the ray exits past it.
  EXPECT_EQ(below.first_opaque(Vec3(0.05, 0.05, 0.05), Vec3(1, 0, 0), 0.12, 10.0), 1);
  // A ray that starts outside and points away meets nothing.
  EXPECT_EQ(below.first_opaque(Vec3(-1, 0.5, 0.5), Vec3(-1, 0, 0), 0.0, 10.0), -1);
}

}  // namespace
}  // namespace evg::mapper
