#pragma once
// PNG (8- and 16-bit) and OpenEXR (float) images. Writes are atomic.
#include <string>
#include <vector>

#include "evg/core/image.hpp"

namespace evg::io {

/// Reads any 8-bit image OpenImageIO knows (PNG in practice). Throws evg::IoError.
ImageU8 read_image_u8(const std::string& path);
/// Reads a 16-bit image (instance ids, depth in mm; 8-bit files are scaled by OpenImageIO).
ImageU16 read_image_u16(const std::string& path);
/// Reads a float image (OpenEXR depth: one channel, metres).
ImageF read_image_f32(const std::string& path);

/// Images larger than this on a side (or with more than 4 channels) are refused from their
/// header, before their pixels are allocated.
constexpr int kMaxImageSide = 32768;

/// A camera's image of a view: InputError naming the file, the view and the camera when its
/// size is not the calibration's `width` x `height` (checked from the header, before decoding).
ImageU8 read_camera_image(const std::string& path, const std::string& view_id,
                          const std::string& camera, int width, int height);

/// What a PNG holds, which decides how it is compressed (lossless in every case; figures in
/// docs/performance.md). Only grey and RGB images are written (no alpha).
enum class PngContent {
  kPicture,      ///< anything else: libpng's adaptive row filters, zlib level 1
  kCameraImage,  ///< a noisy photograph: the average filter and Huffman codes alone (no LZ77),
                 ///< half the time of kPicture and a tenth smaller
  kLabels,       ///< flat label maps (material, instance ids): no filter, zlib level 1
};

void write_png(const std::string& path, const ImageU8& image,
               PngContent content = PngContent::kPicture);
/// Writes a 16-bit PNG (big-endian samples, as the format has them).
void write_png16(const std::string& path, const ImageU16& image,
                 PngContent content = PngContent::kPicture);
/// Writes an OpenEXR file with float channels (zip-compressed at zlib level 1, lossless).
void write_exr(const std::string& path, const ImageF& image);

/// Writes an animated GIF, one subimage per frame (all the same size, 3 channels), looping.
void write_gif(const std::string& path, const std::vector<ImageU8>& frames,
               double frames_per_second);

}  // namespace evg::io
