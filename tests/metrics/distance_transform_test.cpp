#include "evg/metrics/distance_transform.hpp"

#include <gtest/gtest.h>

#include <random>

#include "distance_transform_reference.hpp"

namespace evg::metrics {
namespace {

DenseGrid<std::uint8_t> random_grid(CellIndex dims, double fill, std::uint32_t seed) {
  GridSpec s;
  s.dims = dims;
  DenseGrid<std::uint8_t> g(s);
  std::mt19937 rng(seed);
  std::bernoulli_distribution feature(fill);
  for (std::size_t n = 0; n < g.size(); ++n) g[n] = feature(rng) ? 1 : 0;
  return g;
}

void expect_same(const DenseGrid<float>& a, const DenseGrid<float>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t n = 0; n < a.size(); ++n) ASSERT_EQ(a[n], b[n]) << "cell " << n;
}

TEST(DistanceTransform, MatchesBruteForceOnRandomGrids) {
  const FeatureTest is_one{0xFF, 1};
  int seed = 1;
  for (const CellIndex& dims : {CellIndex(13, 9, 7), CellIndex(1, 17, 5), CellIndex(24, 3, 11)})
    for (double fill : {0.002, 0.03, 0.3}) {
      const auto g = random_grid(dims, fill, seed++);
      expect_same(squared_distance_transform(g, is_one),
                  squared_distance_transform_reference(g, is_one));
    }
}

TEST(DistanceTransform, SingleFeatureGivesSquaredOffsets) {
  GridSpec s;
  s.dims = CellIndex(9, 8, 7);
  DenseGrid<std::uint8_t> g(s, 0);
  const CellIndex f(2, 5, 6);
  g.at(f) = 1;
  const auto d = squared_distance_transform(g, FeatureTest{0xFF, 1});
  for (std::size_t n = 0; n < g.size(); ++n)
    EXPECT_EQ(d[n], float((s.cell_of_linear(n) - f).squaredNorm()));
}

TEST(DistanceTransform, NoFeatureIsInfiniteEverywhere) {
  GridSpec s;
  s.dims = CellIndex(5, 4, 3);
  const DenseGrid<std::uint8_t> g(s, 2);
  const auto d = squared_distance_transform(g, FeatureTest{0xFF, 1});
  for (std::size_t n = 0; n < g.size(); ++n) EXPECT_EQ(d[n], kNoFeature);
}

TEST(DistanceTransform, FeatureTestUsesTheMask) {
  GridSpec s;
  s.dims = CellIndex(4, 1, 1);
  DenseGrid<std::uint8_t> g(s, 2);  // observed, not occupied
  g[3] = 3;                         // observed and occupied
  const auto d = squared_distance_transform(g, FeatureTest{1, 1});
  EXPECT_EQ(d[0], 9.0f);
  EXPECT_EQ(d[3], 0.0f);
}

}  // namespace
}  // namespace evg::metrics
