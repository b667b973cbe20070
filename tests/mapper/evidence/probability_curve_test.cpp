#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "evg/core/error.hpp"
#include "evg/evidence/probability.hpp"

namespace evg::mapper {
namespace {

// A curve of n hypotheses 0.5 m .. 5 m with chance costs around 300 and noise.
RangedFeature noisy_curve(std::size_t n, unsigned seed) {
  RangedFeature f;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> chance(150.0f, 450.0f);
  for (std::size_t k = 0; k < n; ++k) {
    f.ranges.push_back(0.5f + 4.5f * float(k) / float(n - 1));
    f.costs.push_back(chance(rng));
  }
  f.best = 0;
  return f;
}

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

TEST(ProbabilityCurve, CleanDipGivesThePeakThere) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    RangedFeature f = noisy_curve(120, seed);
    const std::size_t dip = 10 + seed * 5;
    f.costs[dip] = 3.0f;
    f.costs[dip - 1] = f.costs[dip + 1] = 40.0f;
    const auto p = range_probabilities(f, SensorModel());
    EXPECT_EQ(std::size_t(std::max_element(p.begin(), p.end()) - p.begin()), dip);
    EXPECT_GT(p[dip], 0.99);
    EXPECT_NEAR(sum(p), 1.0, 1e-9);
  }
}

TEST(ProbabilityCurve, FlatCurveGivesThePrior) {
  RangedFeature f = noisy_curve(50, 3);
  std::fill(f.costs.begin(), f.costs.end(), 80.0f);
  const SensorModel m;
  const auto p = range_probabilities(f, m);
  const auto prior = default_prior(50, m);
  for (std::size_t k = 0; k < p.size(); ++k) EXPECT_NEAR(p[k], prior[k], 1e-12);
  EXPECT_GT(prior.back(), prior.front());  // slightly favours far
  EXPECT_NEAR(prior.back() / prior.front(), 1.0 + m.prior_far_bias, 1e-12);
}

TEST(ProbabilityCurve, ProbabilitiesSumToOneAndFollowTheGivenPrior) {
  RangedFeature f = noisy_curve(80, 9);
  std::vector<double> prior(80, 1.0);
  prior[20] = 1e6;  // an informed prior overrides a weak curve
  const auto p = range_probabilities(f, SensorModel(), prior);
  EXPECT_NEAR(sum(p), 1.0, 1e-9);
  for (double v : p) EXPECT_GE(v, 0.0);
  // Same curve, flat prior: the posterior follows G / H only.
  const auto flat = range_probabilities(f, SensorModel(), std::vector<double>(80, 1.0));
  EXPECT_GT(p[20], flat[20]);
}

TEST(ProbabilityCurve, LargerNoiseSigmaSpreadsThePeak) {
  RangedFeature f = noisy_curve(100, 4);
  f.costs[50] = 2.0f;
  f.costs[49] = 6.0f;
  SensorModel sharp, broad;
  broad.noise_sigma_grey = 4.0;
  const auto ps = range_probabilities(f, sharp), pb = range_probabilities(f, broad);
  EXPECT_GT(ps[50], pb[50]);
  EXPECT_GT(pb[49], ps[49]);
}

TEST(ProbabilityCurve, NonFiniteCostsGetNoProbability) {
  RangedFeature f = noisy_curve(30, 5);
  f.costs[4] = std::numeric_limits<float>::infinity();
  f.costs[5] = std::nanf("");
  const auto p = range_probabilities(f, SensorModel());
  EXPECT_EQ(p[4], 0.0);
  EXPECT_EQ(p[5], 0.0);
  EXPECT_NEAR(sum(p), 1.0, 1e-9);
  std::fill(f.costs.begin(), f.costs.end(), std::numeric_limits<float>::infinity());
  EXPECT_EQ(sum(range_probabilities(f, SensorModel())), 0.0);
}

TEST(ProbabilityCurve, AGrossErrorRateMixesThePriorIntoThePosterior) {
  RangedFeature f = noisy_curve(40, 7);
  f.costs[12] = 2.0f;
  f.costs[30] = std::numeric_limits<float>::infinity();  // outside an image: still nothing
  SensorModel plain, gross;
  gross.gross_error_probability = 0.25;
  const auto p = range_probabilities(f, plain), g = range_probabilities(f, gross);
  // The prior over the finite hypotheses: the default prior without hypothesis 30.
  std::vector<double> prior = default_prior(40, plain);
  prior[30] = 0;
  const double finite = sum(prior);
  for (std::size_t k = 0; k < 40; ++k)
    EXPECT_NEAR(g[k], 0.75 * p[k] + 0.25 * prior[k] / finite, 1e-12) << k;
  EXPECT_EQ(g[30], 0.0);
  EXPECT_NEAR(sum(g), 1.0, 1e-12);
  // Rate 0 is the plain posterior, bit for bit.
  SensorModel zero;
  zero.gross_error_probability = 0.0;
  EXPECT_EQ(range_probabilities(f, zero), p);
}

TEST(ProbabilityCurve, TheEvidenceLeavesTheGrossErrorShareOut) {
  RangedFeature f = noisy_curve(40, 8);
  f.costs[20] = 2.0f;
  SensorModel plain, gross;
  gross.gross_error_probability = 0.2;
  const auto bayes = range_probabilities(f, plain);
  const auto evidence = evidence_probabilities(f, gross);
  // The curve's part only, scaled by 1 - e: no floor of prior under the far hypotheses.
  for (std::size_t k = 0; k < 40; ++k) EXPECT_NEAR(evidence[k], 0.8 * bayes[k], 1e-15) << k;
  EXPECT_LT(evidence[39], 1e-6);
  EXPECT_GT(range_probabilities(f, gross)[39], 0.2 / 40 * 0.9);  // the posterior keeps it
  // Without a gross-error share the evidence is the posterior, bit for bit.
  EXPECT_EQ(evidence_probabilities(f, plain), bayes);
}

TEST(ProbabilityCurve, TheGrossErrorRateFallsWithTheCurvesUniqueness) {
  // Best cost 10 at hypothesis 10; the rival dip (outside its +-2 neighbours) at 10 (1 + u).
  auto curve = [](double u) {
    RangedFeature f = noisy_curve(40, 9);
    f.costs[10] = 10.0f;
    f.costs[30] = float(10.0 * (1.0 + u));
    f.best = 10;
    return f;
  };
  SensorModel m;
  m.gross_error_probability = 0.3;
  EXPECT_EQ(gross_error_rate(curve(0.5), m), 0.3);  // no uniqueness scale: one rate for all
  m.gross_error_uniqueness = 0.5;
  EXPECT_NEAR(gross_error_rate(curve(0.5), m), 0.15, 1e-6);  // u at the scale: half the rate
  EXPECT_NEAR(gross_error_rate(curve(1.5), m), 0.03, 1e-6);  // e / (1 + 3^2)
  EXPECT_NEAR(gross_error_rate(curve(0.0), m), 0.3, 1e-6);   // two equal dips: the full rate
  RangedFeature one_dip = noisy_curve(5, 3);
  one_dip.costs = {10, 11, 12, 11, 10.5f};
  one_dip.best = 0;
  one_dip.costs.resize(3);  // nothing outside the best dip: uniqueness is infinite
  one_dip.ranges.resize(3);
  EXPECT_EQ(gross_error_rate(one_dip, m), 0.0);
  // The posterior mixes in the curve's own rate.
  const RangedFeature f = curve(1.5);
  SensorModel flat = m;
  flat.gross_error_uniqueness = 0.0;
  flat.gross_error_probability = gross_error_rate(f, m);
  const auto a = range_probabilities(f, m), b = range_probabilities(f, flat);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-12) << k;
}

TEST(ProbabilityCurve, MismatchedLengthsAreAShapeError) {
  RangedFeature f = noisy_curve(30, 6);
  f.ranges.pop_back();
  EXPECT_THROW((void)range_probabilities(f, SensorModel()), ShapeError);
  RangedFeature g = noisy_curve(30, 6);
  EXPECT_THROW((void)range_probabilities(g, SensorModel(), std::vector<double>(3, 1.0)),
               ShapeError);
}

}  // namespace
}  // namespace evg::mapper
