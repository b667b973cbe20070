#pragma once
// Prior Probe (docs/sensor-model.md): the prior along a stereo ray from the evidence already
// in the grid along its line of sight, P(D = k) proportional to
//   default_prior_k * p_k,  p_k = 1 / (1 + exp(-prior_probe_scale * L_k)),
// L_k the largest log-odds of the cells the ray crosses around hypothesis k (from half-way to
// the previous hypothesis to half-way to the next).
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/match_curve.hpp"
#include "evg/evidence/sensor_model.hpp"

namespace evg::mapper {

/// The probed log-odds L_k per hypothesis (0 outside the grid).
[[nodiscard]] std::vector<float> probe_log_odds(const DenseGrid<float>& grid,
                                                const RangedFeature& feature);

/// The informed prior (sums to 1) for range_probabilities().
[[nodiscard]] std::vector<double> probe_prior(const DenseGrid<float>& grid,
                                              const RangedFeature& feature,
                                              const SensorModel& model);

}  // namespace evg::mapper
