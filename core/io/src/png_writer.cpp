#include "png_writer.hpp"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdint>
#include <cstdio>

#include "evg/core/error.hpp"

namespace evg::io::png_detail {
namespace {

constexpr std::size_t kMessageSize = 256;  // libpng's error text, kept for the IoError

// libpng reports errors by longjmp: only plain data lives in this frame, so nothing with a
// destructor is skipped. False on an error, whose text libpng's handler put in `message`.
bool write_rows(std::FILE* out, const unsigned char* bytes, int width, int height, int channels,
                int bit_depth, PngContent content, char* message) {
  png_structp png = png_create_write_struct(
      PNG_LIBPNG_VER_STRING, message,
      [](png_structp p, png_const_charp text) {
        char* m = static_cast<char*>(png_get_error_ptr(p));
        std::snprintf(m, kMessageSize, "%s", text);
        png_longjmp(p, 1);
      },
      nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, out);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), bit_depth,
               channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 1);  // level 6 (the default) costs several times as much
  if (content == PngContent::kCameraImage) {
    // Sensor noise leaves LZ77 few matches: Huffman codes of the average filter's residuals
    // are smaller than level 1 with adaptive filters, and twice as fast.
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_AVG);
    png_set_compression_strategy(png, Z_HUFFMAN_ONLY);
  } else if (content == PngContent::kLabels) {
    // Flat regions: LZ77 runs do all the work, and filtering them only costs time.
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  }
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);  // the file holds big-endian samples
  const std::size_t row = std::size_t(width) * std::size_t(channels) * std::size_t(bit_depth / 8);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(bytes + std::size_t(y) * row));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void write_png_file(const std::string& file, const std::string& path_for_errors,
                    const void* samples, int width, int height, int channels, int bit_depth,
                    PngContent content) {
  // No alpha: OpenImageIO reads an alpha channel as premultiplied, so it would not round-trip.
  if ((channels != 1 && channels != 3) || (bit_depth != 8 && bit_depth != 16))
    throw IoError(path_for_errors, "a PNG is written with 1 or 3 channels of 8 or 16 bits, not " +
                                       std::to_string(channels) + " of " +
                                       std::to_string(bit_depth));
  std::FILE* out = std::fopen(file.c_str(), "wb");
  if (!out) throw IoError(path_for_errors, "cannot open for writing");
  char message[kMessageSize] = "cannot create a PNG writer";
  const bool written = write_rows(out, static_cast<const unsigned char*>(samples), width, height,
                                  channels, bit_depth, content, message);
  const bool write_failed = std::ferror(out) != 0;
  const bool close_failed = std::fclose(out) != 0;
  if (!written) throw IoError(path_for_errors, std::string("cannot write PNG: ") + message);
  if (write_failed || close_failed) throw IoError(path_for_errors, "cannot write PNG: disk error");
}

}  // namespace evg::io::png_detail
