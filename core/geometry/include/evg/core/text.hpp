#pragma once
// Text in pictures: a built-in 5 x 7 bitmap font, so labels need no font library.
#include <string>

#include "evg/core/image.hpp"

namespace evg {

/// Width of `text` drawn at `scale` [px] (5 x 7 glyphs on a 6 px advance, times scale).
[[nodiscard]] int text_width(const std::string& text, int scale = 1);

/// Draws `text` into a 3-channel image with a built-in 5 x 7 bitmap font (upper case, digits,
/// a little punctuation; lower case drawn as upper case, anything else as '?'), top left at
/// (x, y), clipped to the image.
void draw_text(ImageU8& rgb, int x, int y, const std::string& text, int scale = 1,
               Rgb8 colour = {255, 255, 255});

}  // namespace evg
