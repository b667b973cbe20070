#pragma once
// PNG files written with libpng directly, for the compression settings OpenImageIO does not
// expose (docs/performance.md: a camera image in half the time, and smaller).
#include <string>

#include "evg/io/image_io.hpp"

namespace evg::io::png_detail {

/// Writes `height` rows of `width` x `channels` samples (1 or 3 channels, grey or RGB; 8 or
/// 16 bits, 16-bit samples in host order) to `file`, compressed as `content` asks. Throws
/// evg::IoError naming `path_for_errors`.
void write_png_file(const std::string& file, const std::string& path_for_errors,
                    const void* samples, int width, int height, int channels, int bit_depth,
                    PngContent content);

}  // namespace evg::io::png_detail
