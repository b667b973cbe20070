#pragma once
// Match curve -> probability along the ray (docs/sensor-model.md, "Bayes' rule"):
//   P(D = k | curve) proportional to P(D = k) G(c_k) / H(c_k),
// H the histogram of the curve's own values (chance matches), G the Gaussian noise model of the
// correct match, P(D = k) the prior along the ray.
#include <cstddef>
#include <vector>

#include "evg/core/match_curve.hpp"
#include "evg/evidence/sensor_model.hpp"

namespace evg::mapper {

/// The default prior over n hypotheses, slightly favouring far: 1 + bias k / (n - 1), sum 1.
[[nodiscard]] std::vector<double> default_prior(std::size_t n, const SensorModel& model);

/// Posterior over the feature's hypotheses (sums to 1), or all zeros when the curve has no
/// finite cost. `prior` (same length as the curve, any positive scale) defaults to
/// default_prior(). Throws evg::ShapeError when the lengths disagree.
[[nodiscard]] std::vector<double> range_probabilities(const RangedFeature& feature,
                                                      const SensorModel& model,
                                                      const std::vector<double>& prior = {});

/// The curve's gross-error rate: gross_error_probability, lowered by the curve's uniqueness
/// when gross_error_uniqueness is set (sensor_model.hpp).
[[nodiscard]] double gross_error_rate(const RangedFeature& feature, const SensorModel& model);

/// What a ray's evidence is built from: the curve's part of the posterior alone,
/// (1 - e) P_bayes(D = k | curve), e the model's gross_error_probability. The gross-error share
/// says nothing of where along the ray the surface is, so it adds neither occupied nor empty
/// evidence (and the ray keeps the few hypotheses of its dips instead of all of them). The same
/// as range_probabilities() when e is 0. Throws as range_probabilities().
[[nodiscard]] std::vector<double> evidence_probabilities(const RangedFeature& feature,
                                                         const SensorModel& model,
                                                         const std::vector<double>& prior = {});

}  // namespace evg::mapper
