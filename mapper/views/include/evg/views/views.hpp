#pragma once
// Pictures of a coloured grid: the grid's opaque cells with the colours projected onto them.
// Panoramas and runthroughs are in panorama.hpp, the plan view in plan_view.hpp.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/image.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/grid_io.hpp"

namespace evg::mapper {

/// The views' colours where a ray or column meets no opaque cell, and of an opaque cell that no
/// image painted (magenta, so that it is never mistaken for a dark surface).
inline constexpr Rgb8 kNoCellColour{0, 0, 0};
inline constexpr Rgb8 kUnpaintedColour{255, 0, 255};

/// An evidence grid, the threshold that makes a cell opaque, and the colours of its cells.
/// Holds references: the grid and the colours must outlive it.
class ColouredGrid {
 public:
  /// Throws evg::ShapeError when the colours belong to a grid of another shape.
  ColouredGrid(const DenseGrid<float>& log_odds, const io::SparseColours& colours,
               float opaque_above = kOccupiedAbove);
  [[nodiscard]] const GridSpec& spec() const { return grid_.spec(); }
  [[nodiscard]] bool opaque(const CellIndex& c) const { return grid_.at(c) > opaque_above_; }
  [[nodiscard]] const DenseGrid<float>& log_odds() const { return grid_; }
  [[nodiscard]] float opaque_above() const { return opaque_above_; }
  /// The cell's colour, if any image painted it.
  [[nodiscard]] std::optional<Rgb8> colour(std::size_t linear) const;

 private:
  const DenseGrid<float>& grid_;
  const io::SparseColours& colours_;
  float opaque_above_;
};

/// Camera heights of the panoramas, above the floor.
struct ViewHeights {
  double mouse_m = 0.08;  ///< just above the floor [m]
  double knee_m = 0.5;    ///< the stereo cameras' height [m]
  double eye_m = 1.5;     ///< a standing person's eyes [m]
  void validate() const;  ///< throws evg::InputError naming the height
};

/// A panorama's standpoint: position and heading (the panorama is level).
struct Standpoint {
  Vec3 p_world{0, 0, 0};  ///< [m]
  double yaw_rad = 0.0;   ///< centre of the panorama, counter-clockwise from +x [rad]
};

/// Parses "x,y,z,yaw" (metres, degrees). Throws evg::InputError naming `key` and the text.
[[nodiscard]] Standpoint parse_standpoint(const std::string& text, const std::string& key);

/// A runthrough holds every frame in memory for its GIF: more frames than this are refused.
constexpr std::size_t kMaxRunthroughFrames = 2000;

/// Standpoints along the data set's traverse at `height_m` above the floor: one per stop (the
/// mean position of its ground views) plus `between` interpolated ones between stops, facing the
/// direction of travel. Throws evg::InputError if the data set has no ground views, or (naming
/// `between` and the frame count it would make) beyond kMaxRunthroughFrames.
[[nodiscard]] std::vector<Standpoint> traverse_standpoints(const io::Dataset& dataset,
                                                           double height_m, int between = 1);

}  // namespace evg::mapper
