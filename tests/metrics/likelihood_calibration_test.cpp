// The likelihood's calibration against known answers: hypothesis intervals, a tiny data set
// whose true depth is known, posteriors calibrated and overconfident by construction, and a
// fit that must find the frequency a family of posteriors was drawn from.
#include "evg/metrics/likelihood_calibration.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "evg/core/error.hpp"
#include "evg/test/temp_dir.hpp"
#include "tiny_truth_dataset.hpp"

namespace evg::metrics {
namespace {

TEST(HypothesisHolding, IntervalsRunHalfWayToEachNeighbour) {
  const std::vector<float> r{1.0f, 2.0f, 4.0f};
  EXPECT_EQ(hypothesis_holding(r, 0.5), 0);  // the first interval mirrors its upper half
  EXPECT_EQ(hypothesis_holding(r, 1.49), 0);
  EXPECT_EQ(hypothesis_holding(r, 1.5), 1);
  EXPECT_EQ(hypothesis_holding(r, 2.99), 1);
  EXPECT_EQ(hypothesis_holding(r, 3.0), 2);
  EXPECT_EQ(hypothesis_holding(r, 4.99), 2);  // the last interval mirrors its lower half
  EXPECT_EQ(hypothesis_holding(r, 5.0), -1);
  EXPECT_EQ(hypothesis_holding(r, 0.49), -1);
  EXPECT_EQ(hypothesis_holding(r, std::nan("")), -1);
  EXPECT_EQ(hypothesis_holding({}, 1.0), -1);
}

// A feature at pixel (x, y) of camera 0 with hypotheses at z-depths `z` (along its ray).
RangedFeature feature_at(const Rig& rig, int x, int y, const std::vector<double>& z) {
  const CameraModel& m = rig.cameras[0].model;
  const Vec3 ray((x - m.cx) / m.fx, (y - m.cy) / m.fy, 1);
  RangedFeature f;
  f.pixel = Vec2(x, y);
  for (double d : z) {
    f.ranges.push_back(float(d * ray.norm()));
    f.costs.push_back(10.0f);
  }
  f.best = 0;
  return f;
}

TEST(TrueHypotheses, TheTruthDepthPicksTheHypothesisAndCountsTheRest) {
  test::TempDir dir;
  const Rig rig = write_tiny_truth_dataset(dir.path());
  io::RangesFile file;
  ViewRanges view;
  view.view_id = "v000";
  view.features = {feature_at(rig, 10, 20, {1.0, 1.5, 1.9, 2.3, 3.0}),  // 2.0 m: index 2
                   feature_at(rig, 40, 30, {1.95, 2.2, 2.6}),           // index 0
                   feature_at(rig, 20, 10, {0.5, 0.8, 1.0}),            // all nearer
                   feature_at(rig, 5, 5, {1.0, 2.0, 3.0})};             // the pixel saw nothing
  RangedFeature unranged = feature_at(rig, 30, 30, {1.0, 2.0});
  unranged.best = -1;
  view.features.push_back(unranged);
  file.views.push_back(view);
  const TrueHypotheses t = true_hypotheses(file, dir.path());
  ASSERT_EQ(t.features.size(), 2u);
  EXPECT_EQ(t.features[0].feature, 0u);
  EXPECT_EQ(t.features[0].index, 2);
  EXPECT_EQ(t.features[1].feature, 1u);
  EXPECT_EQ(t.features[1].index, 0);
  EXPECT_EQ(t.outside_search, 1u);
  EXPECT_EQ(t.no_truth, 1u);
  EXPECT_EQ(t.unranged, 1u);
}

TEST(TrueHypotheses, AViewTheDataSetLacksIsNamed) {
  test::TempDir dir;
  (void)write_tiny_truth_dataset(dir.path());
  io::RangesFile file;
  file.views.push_back({"v999", {}});
  try {
    (void)true_hypotheses(file, dir.path());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "v999");
  }
}

// `n` two-hypothesis features, the first `true_first` of them true at hypothesis 0.
struct TwoWay {
  io::RangesFile file;
  TrueHypotheses truths;
  TwoWay(int n, int true_first) {
    ViewRanges view;
    view.view_id = "v";
    for (int i = 0; i < n; ++i) {
      RangedFeature f;
      f.ranges = {1.0f, 2.0f};
      f.costs = {1.0f, 2.0f};
      f.best = 0;
      view.features.push_back(f);
      truths.features.push_back({0, std::size_t(i), i < true_first ? 0 : 1});
    }
    file.views.push_back(view);
  }
};

PosteriorFn constant(double p0) {
  return [p0](const RangedFeature&) { return std::vector<double>{p0, 1 - p0}; };
}

TEST(MeasureLikelihood, ACalibratedPosteriorHasNoCalibrationError) {
  const TwoWay data(1000, 700);  // hypothesis 0 is true 70% of the time, and says 0.7
  const LikelihoodCalibration c = measure_likelihood(data.file, data.truths, constant(0.7));
  EXPECT_EQ(c.features, 1000u);
  EXPECT_NEAR(c.calibration_error, 0.0, 1e-12);
  EXPECT_NEAR(c.top_calibration_error, 0.0, 1e-12);
  EXPECT_NEAR(c.top_accuracy, 0.7, 1e-12);
  EXPECT_NEAR(c.top_within_one, 1.0, 1e-12);  // two hypotheses: always within one
  EXPECT_NEAR(c.mean_confidence, 0.7, 1e-12);
  EXPECT_NEAR(c.mean_log_loss, -(0.7 * std::log(0.7) + 0.3 * std::log(0.3)), 1e-12);
  EXPECT_NEAR(c.mean_true_probability, 0.7 * 0.7 + 0.3 * 0.3, 1e-12);
  EXPECT_EQ(c.bins[7].count, 1000u);  // 0.7 falls in [0.7, 0.8)
  EXPECT_NEAR(c.bins[7].frequency, 0.7, 1e-12);
  EXPECT_EQ(c.bins[3].count, 1000u);  // 0.3 in [0.3, 0.4)
  EXPECT_NEAR(c.bins[3].frequency, 0.3, 1e-12);
}

TEST(MeasureLikelihood, AnOverconfidentPosteriorShowsItsGap) {
  const TwoWay data(1000, 700);
  const LikelihoodCalibration c = measure_likelihood(data.file, data.truths, constant(1.0));
  EXPECT_NEAR(c.top_calibration_error, 0.3, 1e-12);  // says 1, right 70% of the time
  EXPECT_NEAR(c.calibration_error, 0.3, 1e-12);      // both bins are 0.3 off
  EXPECT_NEAR(c.mean_log_loss, -0.3 * std::log(kLogLossFloor), 1e-9);
  EXPECT_EQ(c.bins.back().count, 1000u);  // probability 1 belongs to the last bin
}

TEST(MeasureLikelihood, WithinOneCountsTheTrueHypothesisAndItsNeighbours) {
  // Five hypotheses, the posterior's top at 2, the truth at each in turn.
  io::RangesFile file;
  TrueHypotheses truths;
  ViewRanges view;
  for (int i = 0; i < 5; ++i) {
    RangedFeature f;
    f.ranges = {1, 2, 3, 4, 5};
    f.costs = {9, 9, 1, 9, 9};
    view.features.push_back(f);
    truths.features.push_back({0, std::size_t(i), i});
  }
  file.views.push_back(view);
  const PosteriorFn peaked = [](const RangedFeature&) {
    return std::vector<double>{0.1, 0.1, 0.6, 0.1, 0.1};
  };
  const LikelihoodCalibration c = measure_likelihood(file, truths, peaked);
  EXPECT_NEAR(c.top_accuracy, 0.2, 1e-12);
  EXPECT_NEAR(c.top_within_one, 0.6, 1e-12);
  EXPECT_NEAR(c.mean_true_probability, (0.1 * 4 + 0.6) / 5, 1e-12);
}

TEST(MeasureLikelihood, TheSameSumsForOneThreadAsForAll) {
  TwoWay data(20000, 13000);
  PosteriorFn varying = [](const RangedFeature& f) {
    const double p = 0.5 + 0.4 * std::sin(double(f.costs[0]));
    return std::vector<double>{p, 1 - p};
  };
  for (std::size_t i = 0; i < data.file.views[0].features.size(); ++i)
    data.file.views[0].features[i].costs[0] = float(i) * 0.37f;
  const LikelihoodCalibration all = measure_likelihood(data.file, data.truths, varying, 17);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const LikelihoodCalibration single = measure_likelihood(data.file, data.truths, varying, 17);
  EXPECT_EQ(all.mean_log_loss, single.mean_log_loss);
  EXPECT_EQ(all.calibration_error, single.calibration_error);
  for (std::size_t b = 0; b < all.bins.size(); ++b)
    EXPECT_EQ(all.bins[b].mean_predicted, single.bins[b].mean_predicted);
}

TEST(MeasureLikelihood, BadBinCountsAndWrongLengthsAreRefused) {
  const TwoWay data(10, 5);
  EXPECT_THROW((void)measure_likelihood(data.file, data.truths, constant(0.5), 1), InputError);
  const PosteriorFn short_one = [](const RangedFeature&) { return std::vector<double>{1.0}; };
  EXPECT_THROW((void)measure_likelihood(data.file, data.truths, short_one), ShapeError);
}

TEST(FitLikelihood, FindsTheFrequencyTheOutcomesWereDrawnFrom) {
  const TwoWay data(1000, 700);
  const PosteriorWith family = [](const std::vector<double>& v) { return constant(v[0]); };
  const LikelihoodFit fit =
      fit_likelihood(data.file, data.truths, family, {{"p", 0.05, 0.95, 0.5, false}}, 9);
  ASSERT_EQ(fit.values.size(), 1u);
  EXPECT_NEAR(fit.values[0], 0.7, 0.002);  // the log loss is a proper scoring rule
  EXPECT_EQ(fit.scan.size(), 9u);
  EXPECT_NEAR(fit.mean_log_loss, -(0.7 * std::log(0.7) + 0.3 * std::log(0.3)), 1e-5);
}

TEST(FitLikelihood, FitsTwoParametersTogether) {
  // Two groups told apart by their first cost: hypothesis 0 is true for 80% of group A
  // (cost 0) and for 40% of group B (cost 1); the family says a for A and b for B.
  TwoWay data(1000, 400);
  for (int i = 0; i < 500; ++i) {
    data.file.views[0].features[std::size_t(i)].costs[0] = 0.0f;
    data.truths.features[std::size_t(i)].index = i < 400 ? 0 : 1;
    data.file.views[0].features[std::size_t(500 + i)].costs[0] = 1.0f;
    data.truths.features[std::size_t(500 + i)].index = i < 200 ? 0 : 1;
  }
  const PosteriorWith family = [](const std::vector<double>& v) -> PosteriorFn {
    return [v](const RangedFeature& f) {
      const double p = f.costs[0] == 0.0f ? v[0] : v[1];
      return std::vector<double>{p, 1 - p};
    };
  };
  const LikelihoodFit fit =
      fit_likelihood(data.file, data.truths, family,
                     {{"a", 0.05, 0.95, 0.5, true}, {"b", 0.05, 0.95, 0.5, false}});
  ASSERT_EQ(fit.values.size(), 2u);
  EXPECT_NEAR(fit.values[0], 0.8, 0.005);
  EXPECT_NEAR(fit.values[1], 0.4, 0.005);
}

TEST(FitLikelihood, BoundsThatDoNotHoldTheStartAreRefusedByName) {
  const TwoWay data(10, 5);
  const PosteriorWith family = [](const std::vector<double>& v) { return constant(v[0]); };
  try {
    (void)fit_likelihood(data.file, data.truths, family, {{"sigma", 0.0, 2.0, 1.0, true}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "sigma");  // a log-scale search cannot start at 0
  }
  EXPECT_THROW((void)fit_likelihood(data.file, data.truths, family, {{"p", 0.5, 0.9, 0.2, false}}),
               InputError);
  EXPECT_THROW((void)fit_likelihood(data.file, data.truths, family, {}), InputError);
}

}  // namespace
}  // namespace evg::metrics
