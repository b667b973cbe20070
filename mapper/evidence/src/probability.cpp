#include "evg/evidence/probability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "evg/core/error.hpp"
#include "evg/evidence/evidence.hpp"

namespace evg::mapper {
namespace {

// Density of the curve's own finite values at each of them, up to a common factor
// (the histogram's bin width and sample count cancel in the normalisation).
std::vector<double> own_histogram_density(const std::vector<float>& costs, int bins) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (float c : costs) {
    if (!std::isfinite(c)) continue;
    lo = std::min(lo, double(c));
    hi = std::max(hi, double(c));
  }
  std::vector<double> density(costs.size(), 1.0);
  if (!(hi > lo)) return density;  // a flat curve: every value equally likely by chance
  const double scale = bins / (hi - lo);
  auto bin_of = [&](float c) { return std::min(bins - 1, int((c - lo) * scale)); };
  std::vector<int> count(bins, 0);
  for (float c : costs)
    if (std::isfinite(c)) ++count[bin_of(c)];
  for (std::size_t k = 0; k < costs.size(); ++k)
    if (std::isfinite(costs[k])) density[k] = count[bin_of(costs[k])];
  return density;
}

}  // namespace

std::vector<double> default_prior(std::size_t n, const SensorModel& model) {
  std::vector<double> prior(n, 1.0);
  if (n == 0) return prior;
  double sum = 0;
  for (std::size_t k = 0; k < n; ++k) {
    prior[k] = 1.0 + model.prior_far_bias * (n > 1 ? double(k) / double(n - 1) : 0.0);
    sum += prior[k];
  }
  for (double& p : prior) p /= sum;
  return prior;
}

std::vector<double> range_probabilities(const RangedFeature& feature, const SensorModel& model,
                                        const std::vector<double>& prior_in) {
  const std::size_t n = feature.costs.size();
  if (feature.ranges.size() != n)
    throw ShapeError("feature has " + std::to_string(feature.ranges.size()) + " ranges but " +
                     std::to_string(n) + " costs");
  if (!prior_in.empty() && prior_in.size() != n)
    throw ShapeError("prior has " + std::to_string(prior_in.size()) + " values for " +
                     std::to_string(n) + " hypotheses");
  const std::vector<double> prior = prior_in.empty() ? default_prior(n, model) : prior_in;
  const std::vector<double> chance = own_histogram_density(feature.costs, model.histogram_bins);
  // G: the correct match's cost would be zero but for image noise; Gaussian in its RMS value.
  const double inv_two_var = 1.0 / (2.0 * model.noise_sigma_grey * model.noise_sigma_grey);
  std::vector<double> log_post(n, -std::numeric_limits<double>::infinity());
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < n; ++k) {
    const float c = feature.costs[k];
    if (!std::isfinite(c) || !(prior[k] > 0)) continue;
    log_post[k] =
        std::log(prior[k]) - double(std::max(c, 0.0f)) * inv_two_var - std::log(chance[k]);
    top = std::max(top, log_post[k]);
  }
  std::vector<double> post(n, 0.0);
  if (!std::isfinite(top)) return post;
  double sum = 0;
  for (std::size_t k = 0; k < n; ++k) {
    post[k] = std::exp(log_post[k] - top);
    sum += post[k];
  }
  for (double& p : post) p /= sum;
  // A gross mismatch leaves the range where the prior puts it (docs/sensor-model.md).
  if (const double e = gross_error_rate(feature, model); e > 0) {
    double prior_sum = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (std::isfinite(feature.costs[k])) prior_sum += prior[k];
    for (std::size_t k = 0; k < n; ++k)
      if (std::isfinite(feature.costs[k])) post[k] = (1 - e) * post[k] + e * prior[k] / prior_sum;
  }
  return post;
}

double gross_error_rate(const RangedFeature& feature, const SensorModel& model) {
  const double e = model.gross_error_probability, scale = model.gross_error_uniqueness;
  if (!(e > 0) || !(scale > 0)) return e;
  const double u = uniqueness(feature) / scale;  // infinite for a curve with one dip: rate 0
  return std::isfinite(u) ? e / (1.0 + u * u) : 0.0;
}

std::vector<double> evidence_probabilities(const RangedFeature& feature, const SensorModel& model,
                                           const std::vector<double>& prior) {
  const double e = gross_error_rate(feature, model);
  if (!(e > 0)) return range_probabilities(feature, model, prior);
  SensorModel curve_only = model;
  curve_only.gross_error_probability = 0.0;
  std::vector<double> p = range_probabilities(feature, curve_only, prior);
  for (double& v : p) v *= 1.0 - e;
  return p;
}

}  // namespace evg::mapper
