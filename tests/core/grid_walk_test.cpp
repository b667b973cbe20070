#include "evg/core/grid_walk.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace evg {
namespace {
GridSpec unit_grid() {
  GridSpec s;
  s.dims = CellIndex(10, 10, 10);
  s.cell_size = 1.0;
  return s;
}
}  // namespace

TEST(GridWalk, AxisAlignedSegmentVisitsEachCellOnce) {
  std::vector<CellIndex> cells;
  walk_segment(unit_grid(), Vec3(0.5, 0.5, 0.5), Vec3(5.5, 0.5, 0.5),
               [&](const CellIndex& c, double, double) {
                 cells.push_back(c);
                 return true;
               });
  ASSERT_EQ(cells.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(cells[i], CellIndex(i, 0, 0));
}

TEST(GridWalk, ClipsToTheGridAndReportsDistances) {
  double first_t = -1, last_exit = -1;
  int n = walk_segment(unit_grid(), Vec3(-5, 0.5, 0.5), Vec3(20, 0.5, 0.5),
                       [&](const CellIndex&, double t0, double t1) {
                         if (first_t < 0) first_t = t0;
                         last_exit = t1;
                         return true;
                       });
  EXPECT_EQ(n, 10);
  EXPECT_NEAR(first_t, 5.0, 1e-6);
  EXPECT_NEAR(last_exit, 15.0, 1e-6);
}

TEST(GridWalk, StopsEarly) {
  int n = walk_segment(unit_grid(), Vec3(0.5, 0.5, 0.5), Vec3(9.5, 9.5, 9.5),
                       [&](const CellIndex&, double, double) { return false; });
  EXPECT_EQ(n, 1);
}

// Property: every visited cell is face-adjacent to the previous one and contains a point of
// the segment; the cell of each endpoint is visited.
TEST(GridWalk, RandomSegmentsAreConnectedAndCoverEndpoints) {
  const GridSpec s = unit_grid();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.01, 9.99);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    std::vector<CellIndex> cells;
    walk_segment(s, a, b, [&](const CellIndex& c, double t0, double t1) {
      const Vec3 mid = a + (b - a).normalized() * (0.5 * (t0 + t1));
      EXPECT_EQ(s.cell_of(mid), c);
      cells.push_back(c);
      return true;
    });
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells.front(), s.cell_of(a));
    EXPECT_EQ(cells.back(), s.cell_of(b));
    for (std::size_t i = 1; i < cells.size(); ++i)
      EXPECT_EQ((cells[i] - cells[i - 1]).cwiseAbs().sum(), 1);
  }
}

}  // namespace evg

namespace evg {
namespace {

// The plain first-opaque walk of the colour and panorama references: cells whose exit lies
// before near_m are passed over, the walk ends at max_range_m.
TEST(GridWalk, FirstCellAboveHonoursNearAndFar) {
  DenseGrid<float> g(unit_grid(), -1.0f);
  g.at(CellIndex(2, 0, 0)) = 1.0f;
  g.at(CellIndex(6, 0, 0)) = 0.5f;  // not above 0.5
  g.at(CellIndex(7, 0, 0)) = 2.0f;
  const Vec3 from(0.5, 0.5, 0.5), x(1, 0, 0);
  auto cell = [&](int i) { return std::int64_t(g.spec().linear(CellIndex(i, 0, 0))); };
  EXPECT_EQ(first_cell_above(g, from, x, 0.0, 20.0, 0.5f), cell(2));
  EXPECT_EQ(first_cell_above(g, from, x, 2.0, 20.0, 0.5f), cell(2));  // it leaves at 2.5
  EXPECT_EQ(first_cell_above(g, from, x, 3.0, 20.0, 0.5f), cell(7));
  EXPECT_EQ(first_cell_above(g, from, x, 3.0, 6.0, 0.5f), -1);
  EXPECT_EQ(first_cell_above(g, from, x, 3.0, 20.0, 0.4f), cell(6));
}

// The plan views' column rule: the longest run above the threshold, ties to the higher run.
TEST(Grid, LargestClusterOfAColumn) {
  DenseGrid<float> g(unit_grid(), 0.0f);
  for (int k : {0, 1, 4, 5, 6, 9}) g.at(CellIndex(3, 4, k)) = 1.0f;
  EXPECT_EQ(largest_cluster(g, 3, 4, 0.5f).bottom, 4);
  EXPECT_EQ(largest_cluster(g, 3, 4, 0.5f).top, 6);
  g.at(CellIndex(3, 4, 2)) = 1.0f;  // now 0..2 ties 4..6: the higher wins
  EXPECT_EQ(largest_cluster(g, 3, 4, 0.5f).bottom, 4);
  EXPECT_TRUE(largest_cluster(g, 3, 4, 1.0f).empty());
  EXPECT_TRUE(largest_cluster(g, 0, 0, 0.5f).empty());
}

}  // namespace
}  // namespace evg
