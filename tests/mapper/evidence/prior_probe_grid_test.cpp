#include <gtest/gtest.h>

#include <numeric>

#include "evg/evidence/prior_probe.hpp"
#include "evg/evidence/probability.hpp"

namespace evg::mapper {
namespace {

DenseGrid<float> slab_grid() {
  GridSpec s;
  s.dims = CellIndex(150, 20, 20);
  s.cell_size = 0.02;
  s.origin = Vec3(0, -0.2, 0.4);
  DenseGrid<float> g(s, 0.0f);
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 20; ++j) {
      g.at(CellIndex(100, j, k)) = 5.0f;                               // a wall at x = 2.00 .. 2.02
      for (int i = 50; i < 75; ++i) g.at(CellIndex(i, j, k)) = -5.0f;  // known empty 1.0 .. 1.5
    }
  return g;
}

RangedFeature along_x(const std::vector<float>& ranges) {
  RangedFeature f;
  f.origin_world = Vec3(0.005, 0.01, 0.61);
  f.direction_world = Vec3::UnitX();
  f.ranges = ranges;
  f.costs.assign(ranges.size(), 10.0f);
  f.best = 0;
  return f;
}

std::vector<float> ranges_0_5_to_2_9() {
  std::vector<float> r;
  for (int k = 0; k <= 24; ++k) r.push_back(0.5f + 0.1f * k);
  return r;
}

TEST(PriorProbeGrid, ProbesTheLargestLogOddsAroundEachHypothesis) {
  const auto g = slab_grid();
  const auto f = along_x(ranges_0_5_to_2_9());
  const auto L = probe_log_odds(g, f);
  ASSERT_EQ(L.size(), f.ranges.size());
  for (std::size_t k = 0; k < L.size(); ++k) {
    const double r = f.ranges[k];
    if (std::abs(r - 2.0) < 0.04)
      EXPECT_EQ(L[k], 5.0f) << r;
    else if (r > 1.06 && r < 1.44)
      EXPECT_EQ(L[k], -5.0f) << r;
    else if (r < 0.94 || (r > 1.56 && r < 1.94) || r > 2.1)
      EXPECT_EQ(L[k], 0.0f) << r;
  }
}

TEST(PriorProbeGrid, OutsideTheGridIsUnknown) {
  const auto g = slab_grid();
  auto f = along_x({4.0f, 5.0f});  // beyond the grid's 3 m
  for (float v : probe_log_odds(g, f)) EXPECT_EQ(v, 0.0f);
}

TEST(PriorProbeGrid, PriorFavoursAccumulatedOccupancy) {
  const auto g = slab_grid();
  const auto f = along_x(ranges_0_5_to_2_9());
  SensorModel m;
  m.prior_probe_scale = 1.0;
  const auto prior = probe_prior(g, f, m);
  EXPECT_NEAR(std::accumulate(prior.begin(), prior.end(), 0.0), 1.0, 1e-12);
  const auto top = std::max_element(prior.begin(), prior.end()) - prior.begin();
  EXPECT_NEAR(f.ranges[top], 2.0, 0.01);
  EXPECT_LT(prior[7], prior[2]);  // 1.2 m is known empty; 0.7 m unknown
  m.prior_probe_scale = 0.0;      // no effect: the default prior
  const auto flat = probe_prior(g, f, m), def = default_prior(f.ranges.size(), m);
  for (std::size_t k = 0; k < flat.size(); ++k) EXPECT_NEAR(flat[k], def[k], 1e-12);
}

TEST(PriorProbeGrid, PullsAnAmbiguousCurveToTheKnownSurface) {
  const auto g = slab_grid();
  auto f = along_x(ranges_0_5_to_2_9());
  std::fill(f.costs.begin(), f.costs.end(), 300.0f);
  f.costs[7] = f.costs[15] = 4.0f;  // equal dips at 1.2 m (known empty) and 2.0 m
  SensorModel m;
  const auto plain = range_probabilities(f, m);
  const auto probed = range_probabilities(f, m, probe_prior(g, f, m));
  EXPECT_GT(probed[15], 0.9);
  EXPECT_GT(probed[15], plain[15]);
  EXPECT_LT(probed[7], plain[7]);
}

}  // namespace
}  // namespace evg::mapper
