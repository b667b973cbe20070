#pragma once
// Internals shared by the colour kernels (fast and reference); not part of the public API.
#include <cstdint>
#include <functional>
#include <vector>

#include "evg/mapper/colour.hpp"

namespace evg::mapper::detail {

/// Fills winners (width * height, -1 where no cell) with the index into `cells` of the cell
/// each sampled pixel of image `source` lands on.
using WinnerFn = std::function<void(std::size_t source, std::vector<std::int32_t>& winners)>;

/// Runs winner_fn for every image (in parallel, chunked) and folds the per-image mean colour
/// of each cell into the statistics in image order, so the result is deterministic.
void paint_all(const std::vector<ColourSource>& sources, const ColourOptions& options,
               const WinnerFn& winner_fn, CellColours& colours, const ProgressFn& progress);

/// Throws evg::ShapeError when an image does not match its camera or lacks 1 or 3 channels.
void check_sources(const std::vector<ColourSource>& sources);

}  // namespace evg::mapper::detail
