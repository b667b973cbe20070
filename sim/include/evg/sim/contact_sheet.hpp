#pragma once
// Contact sheets: labelled grids of thumbnails so a person can look at what was rendered.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "evg/core/image.hpp"

namespace evg::sim {

/// Width of `text` drawn at `scale` [px] (5 x 7 glyphs on a 6 px advance, times scale).
[[nodiscard]] int text_width(const std::string& text, int scale = 1);

/// Draws `text` into a 3-channel image with a built-in 5 x 7 bitmap font (upper case, digits,
/// a little punctuation; lower case drawn as upper case, anything else as '?'), top left at
/// (x, y), clipped to the image.
void draw_text(ImageU8& rgb, int x, int y, const std::string& text, int scale = 1,
               Rgb8 colour = {255, 255, 255});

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
