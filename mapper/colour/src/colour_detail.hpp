#pragma once
// Internals shared by the colour kernels (fast and reference); not part of the public API.
#include <cstdint>
#include <functional>
#include <vector>

#include "evg/colour/colour.hpp"

namespace evg::mapper::detail {

/// The sampled pixels of an image: every stride-th pixel in x and y, row by row.
struct PixelSamples {
  int stride = 1;
  int cols = 0;
  int rows = 0;
  PixelSamples(const CameraModel& camera, int pixel_stride)
      : stride(pixel_stride),
        cols((camera.width + pixel_stride - 1) / pixel_stride),
        rows((camera.height + pixel_stride - 1) / pixel_stride) {}
  [[nodiscard]] std::size_t size() const { return std::size_t(cols) * std::size_t(rows); }
  [[nodiscard]] int u(std::size_t n) const { return int(n % std::size_t(cols)) * stride; }
  [[nodiscard]] int v(std::size_t n) const { return int(n / std::size_t(cols)) * stride; }
};

/// Fills winners (one per sampled pixel, PixelSamples order, -1 where no cell) with the index
/// into `cells` of the cell each sampled pixel of image `source` lands on.
using WinnerFn = std::function<void(std::size_t source, std::vector<std::int32_t>& winners)>;

/// Runs winner_fn for every image (in parallel, chunked) and folds the per-image mean colour
/// of each cell into the statistics in image order, so the result is deterministic.
void paint_all(const std::vector<ColourSource>& sources, const ColourOptions& options,
               const WinnerFn& winner_fn, CellColours& colours, const ProgressFn& progress);

/// Throws evg::ShapeError when an image does not match its camera or lacks 1 or 3 channels.
void check_sources(const std::vector<ColourSource>& sources);

/// Index into a sorted cell list of a linear cell index, by grid row: a short search instead
/// of one over millions of cells.
class CellSlots {
 public:
  CellSlots(const GridSpec& spec, const std::vector<std::uint32_t>& cells);
  /// Index into cells of `linear`, or -1.
  [[nodiscard]] std::int32_t operator()(std::uint32_t linear) const;

 private:
  const std::vector<std::uint32_t>& cells_;
  std::uint32_t row_length_;
  std::vector<std::uint32_t> row_begin_;  ///< per grid row (j, k): first index into cells_
};

}  // namespace evg::mapper::detail

namespace evg::mapper {

/// Reference: walks each sampled pixel's ray through the grid to its first opaque cell.
[[nodiscard]] CellColours project_colours_reference(const DenseGrid<float>& log_odds,
                                                    const std::vector<ColourSource>& sources,
                                                    const ColourOptions& options);

}  // namespace evg::mapper
