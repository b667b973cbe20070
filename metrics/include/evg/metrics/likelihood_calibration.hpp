#pragma once
// Does the match curve's posterior mean what it says? (docs/sensor-model.md, "Calibration")
// The truth's depth gives each ranged feature its true hypothesis; every hypothesis of every
// feature is one prediction (its posterior probability) with one outcome (is it the true one).
// A reliability diagram bins the predictions and compares, per bin, the mean predicted
// probability with the frequency of the true hypothesis; the calibration error is their
// count-weighted gap. The posterior comes in as a function, so this library needs no mapper.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "evg/core/match_curve.hpp"
#include "evg/core/progress.hpp"
#include "evg/io/ranges_io.hpp"

namespace evg::metrics {

/// Index of the hypothesis whose interval (half-way to each neighbour; the end hypotheses
/// extend as far out as in) holds range `t` along the ray; -1 when `t` is outside them all.
[[nodiscard]] int hypothesis_holding(const std::vector<float>& ranges, double t);

/// A feature with a truth: where it lies in the ranges file and which hypothesis is true.
struct TrueHypothesis {
  std::size_t view = 0;     ///< index into RangesFile::views
  std::size_t feature = 0;  ///< index into that view's features
  int index = -1;           ///< the true hypothesis
};

struct TrueHypotheses {
  std::vector<TrueHypothesis> features;  ///< ranged features whose true range was searched
  std::size_t no_truth = 0;              ///< the feature's pixel saw nothing in the truth
  std::size_t outside_search = 0;        ///< the true range lies outside every hypothesis interval
  std::size_t unranged = 0;              ///< no finite cost on the curve
};

/// The true hypothesis of every feature of `ranges`, from the truth depth of `dataset_dir`
/// (the rig the ranges were made with, else the data set's reported one). Throws
/// evg::InputError for a view the data set lacks, evg::IoError for unreadable truth.
[[nodiscard]] TrueHypotheses true_hypotheses(const io::RangesFile& ranges,
                                             const std::string& dataset_dir,
                                             const ProgressFn& progress = {});

/// Posterior over a feature's hypotheses (same length as its curve, summing to 1).
using PosteriorFn = std::function<std::vector<double>(const RangedFeature&)>;

struct ReliabilityBin {
  double lower = 0, upper = 0;  ///< predicted-probability interval [lower, upper)
  std::size_t count = 0;        ///< predictions in it
  double mean_predicted = 0;    ///< their mean probability
  double frequency = 0;         ///< the fraction of them that are the true hypothesis
};

struct LikelihoodCalibration {
  std::size_t features = 0;
  std::vector<ReliabilityBin> bins;      ///< every hypothesis of every feature
  std::vector<ReliabilityBin> top_bins;  ///< each feature's most probable hypothesis only
  double calibration_error = 0;          ///< sum over bins of count / N |predicted - frequency|
  double top_calibration_error = 0;      ///< the same over top_bins (confidence against accuracy)
  double top_accuracy = 0;               ///< how often the most probable hypothesis is the true one
  double top_within_one = 0;             ///< how often it is the true one or a neighbour of it
  double mean_confidence = 0;            ///< mean probability of the most probable hypothesis
  double mean_log_loss = 0;  ///< mean -ln P(true hypothesis), P floored at kLogLossFloor
  double mean_true_probability = 0;
};

/// Probabilities below this count as this in the log loss (a delta at a wrong hypothesis
/// would otherwise cost infinity and swamp every other feature).
inline constexpr double kLogLossFloor = 1e-9;

/// The calibration of `posterior` over the features of `truths` (from `ranges`), with
/// `bin_count` equal-width bins of predicted probability. Deterministic for any thread count.
/// Throws evg::InputError for a bin count outside 2..1000, evg::ShapeError for a posterior of
/// the wrong length.
[[nodiscard]] LikelihoodCalibration measure_likelihood(const io::RangesFile& ranges,
                                                       const TrueHypotheses& truths,
                                                       const PosteriorFn& posterior,
                                                       int bin_count = 10);

/// One parameter a fit may move, searched between `lower` and `upper` (in log space when
/// `log_scale`) from `start`.
struct FitParameter {
  std::string name;
  double lower = 0, upper = 1, start = 0.5;
  bool log_scale = false;
};

/// One point of the scan of the first parameter (the others at their starts).
struct FitPoint {
  double value = 0;
  double mean_log_loss = 0;
};

struct LikelihoodFit {
  std::vector<double> values;  ///< per parameter, the point of least mean log loss found
  double mean_log_loss = 0;
  std::vector<FitPoint> scan;
  int evaluations = 0;
};

/// Posterior for given values of the fit's parameters, in their order.
using PosteriorWith = std::function<PosteriorFn(const std::vector<double>&)>;

/// Fits the parameters of the posterior by the least mean log loss over `truths`, a proper
/// scoring rule (its minimum is the calibrated model). First a scan of `scan_points` values
/// of the first parameter (the others at their starts), then a bounded local search (NLopt:
/// Nelder-Mead for one parameter, BOBYQA for more) from the scan's best point. Deterministic.
/// Throws evg::InputError naming the parameter whose bounds are not lower <= start <= upper
/// (positive when log_scale), or for fewer than 3 scan points.
[[nodiscard]] LikelihoodFit fit_likelihood(const io::RangesFile& ranges,
                                           const TrueHypotheses& truths,
                                           const PosteriorWith& posterior_with,
                                           const std::vector<FitParameter>& parameters,
                                           int scan_points = 17);

[[nodiscard]] std::string likelihood_calibration_json(const LikelihoodCalibration& c);
[[nodiscard]] std::string format_likelihood_calibration(const LikelihoodCalibration& c);

}  // namespace evg::metrics
