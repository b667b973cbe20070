#pragma once
// The brute-force distance transform that tests hold the fast one to; private to evg::metrics.
#include "evg/metrics/distance_transform.hpp"

namespace evg::metrics {

/// Brute force: the minimum over all features, per cell. O(cells x features): tests only.
[[nodiscard]] DenseGrid<float> squared_distance_transform_reference(
    const DenseGrid<std::uint8_t>& grid, FeatureTest is_feature);

}  // namespace evg::metrics
