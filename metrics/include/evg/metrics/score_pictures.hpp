#pragma once
// Pictures of a scored grid for a person to look at: a plan view and horizontal slices, each
// cell coloured by truth x prediction (colour key in docs/metrics.md and key.txt).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/image.hpp"
#include "evg/metrics/traversable.hpp"

namespace evg::metrics {

/// What a picture shows for a cell, from most to least severe (the plan view shows the most
/// severe cell of each column).
enum class CellVerdict : std::uint8_t {
  kFalseFree,      ///< truly occupied, called empty
  kMissed,         ///< truly occupied, called unknown
  kFalseOccupied,  ///< truly free, called occupied
  kTrueOccupied,   ///< truly occupied, called occupied
  kUnknownFree,    ///< truly free, called unknown
  kTrueEmpty,      ///< truly free, called empty
  kUnobserved,     ///< no camera saw the cell: not scored
};
inline constexpr int kVerdictCount = 7;

[[nodiscard]] CellVerdict verdict_of(std::uint8_t cell_class, std::uint8_t truth_flags);
[[nodiscard]] std::array<std::uint8_t, 3> verdict_colour(CellVerdict v);
[[nodiscard]] const char* verdict_name(CellVerdict v);

struct PictureParams {
  std::vector<double> slice_heights_m;  ///< slices at these heights above floor_z [m]
  double plan_min_height_m = 0.03;      ///< plan view from here (above the floor surface) [m]
  double plan_max_height_m = 2.0;       ///< up to here [m above floor_z]
  int pixels_per_cell = 1;              ///< picture scale
  void validate() const;                ///< throws InputError
};

/// Plan view (x right, y up): each pixel the most severe verdict of its column, over the
/// layers whose centre lies between the plan heights.
[[nodiscard]] ImageU8 plan_picture(const DenseGrid<std::uint8_t>& classes,
                                   const DenseGrid<std::uint8_t>& truth, double floor_z,
                                   const PictureParams& params);
/// The z layer holding height_m above floor_z (x right, y up). Throws InputError if outside.
[[nodiscard]] ImageU8 slice_picture(const DenseGrid<std::uint8_t>& classes,
                                    const DenseGrid<std::uint8_t>& truth, double floor_z,
                                    double height_m, int pixels_per_cell);

[[nodiscard]] std::array<std::uint8_t, 3> traversable_colour(TraversableVerdict v);
[[nodiscard]] const char* traversable_verdict_name(TraversableVerdict v);

/// The traversable plan (x right, y up), one pixel block per column. Throws ShapeError when the
/// plan does not have spec's columns.
[[nodiscard]] ImageU8 traversable_picture(const TraversableScore& traversable, const GridSpec& spec,
                                          int pixels_per_cell);

/// Writes plan.png, slice_<h>m.png per height, traversable.png (when `traversable` is given)
/// and key.txt into dir (built under a staging name, then swapped into place). Returns the
/// paths written. Throws ShapeError / InputError.
std::vector<std::string> write_score_pictures(const std::string& dir,
                                              const DenseGrid<std::uint8_t>& classes,
                                              const DenseGrid<std::uint8_t>& truth, double floor_z,
                                              const PictureParams& params,
                                              const TraversableScore* traversable = nullptr);

}  // namespace evg::metrics
