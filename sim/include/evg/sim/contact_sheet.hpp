#pragma once
// Contact sheets: labelled grids of thumbnails so a person can look at what was rendered.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "evg/core/image.hpp"
#include "evg/core/text.hpp"

namespace evg::sim {

// The bitmap font lives in evg::core (evg/core/text.hpp) so score pictures can label too.
using evg::draw_text;
using evg::text_width;

/// Any 1- or 3-channel image box-filtered down by the smallest integer factor that fits
/// w x h, centred on a dark w x h RGB tile. An empty image gives a plain grey tile.
[[nodiscard]] ImageU8 fit_tile(const ImageU8& image, int w, int h);

/// Depth [m] as grey, near bright and far dark up to `max_depth_m`; misses (0) dark blue.
[[nodiscard]] ImageU8 depth_picture(const ImageF& depth, double max_depth_m);

/// A sheet of equal tiles (from fit_tile) in rows of `columns`, each with its label in its top
/// left corner, under a title line.
[[nodiscard]] ImageU8 tile_sheet(const std::vector<ImageU8>& tiles,
                                 const std::vector<std::string>& labels, int columns,
                                 const std::string& title);

}  // namespace evg::sim
