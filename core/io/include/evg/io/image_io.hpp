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

void write_png(const std::string& path, const ImageU8& image);
/// Writes a 16-bit PNG (big-endian samples, as the format has them).
void write_png16(const std::string& path, const ImageU16& image);
/// Writes an OpenEXR file with float channels (zip-compressed, lossless).
void write_exr(const std::string& path, const ImageF& image);

/// Writes an animated GIF, one subimage per frame (all the same size, 3 channels), looping.
void write_gif(const std::string& path, const std::vector<ImageU8>& frames,
               double frames_per_second);

}  // namespace evg::io
