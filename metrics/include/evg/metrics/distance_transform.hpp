#pragma once
// Exact squared Euclidean distance transform of a 3D grid, in cell units.
// Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions" (2012): the 3D
// transform is three 1D lower-envelope-of-parabolas passes (x, then y, then z), each line
// independent, so the passes run in parallel over lines and give the same result every run.
#include <cstdint>
#include <limits>

#include "evg/core/grid.hpp"

namespace evg::metrics {

/// Value of a cell when the grid holds no feature cell at all.
inline constexpr float kNoFeature = std::numeric_limits<float>::infinity();

/// Which cells are features: those with (cell & mask) == value.
struct FeatureTest {
  std::uint8_t mask = 0xFF;
  std::uint8_t value = 1;
  [[nodiscard]] bool operator()(std::uint8_t cell) const { return (cell & mask) == value; }
};

/// Squared distance [cells^2] from each cell centre to the nearest feature cell centre
/// (0 on features; kNoFeature everywhere if there is none). Exact: the values are integers,
/// which floats hold exactly below 2^24, i.e. for grids up to 2364 cells along every axis.
[[nodiscard]] DenseGrid<float> squared_distance_transform(const DenseGrid<std::uint8_t>& grid,
                                                          FeatureTest is_feature);

}  // namespace evg::metrics
