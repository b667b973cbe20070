#pragma once
// Undistortion to the ideal perspective camera (CameraModel::undistorted()), through a remap
// table built once per camera, and the float images the matcher reads.
#include <cstddef>
#include <functional>
#include <vector>

#include "evg/core/image.hpp"
#include "evg/core/rig.hpp"

namespace evg::mapper {

/// A rectified image laid out for matching: four floats per pixel (R, G, B, 0) in grey levels
/// 0..255, rows padded by `border` pixels of zeros on every side so windows never read outside.
/// Monochrome images keep the grey value in channel 0 and zeros in 1 and 2.
struct MatchImage {
  int width = 0;
  int height = 0;
  int border = 0;
  int channels = 3;  ///< 3 (colour) or 1 (grey)
  std::vector<float> data;

  MatchImage() = default;
  MatchImage(int w, int h, int border_px, int channel_count);
  /// Floats per row, borders included.
  [[nodiscard]] std::size_t stride() const { return 4 * std::size_t(width + 2 * border); }
  /// Pixel (x, y) of the image proper; -border <= x < width + border.
  [[nodiscard]] const float* at(int x, int y) const {
    return data.data() + std::size_t(y + border) * stride() + 4 * std::size_t(x + border);
  }
  float* at(int x, int y) {
    return data.data() + std::size_t(y + border) * stride() + 4 * std::size_t(x + border);
  }
};

/// Per camera of a rig, the source pixel in the raw (distorted) image of every pixel of the
/// ideal image; images are resampled bilinearly.
class Rectifier {
 public:
  explicit Rectifier(const Rig& rig);

  [[nodiscard]] std::size_t size() const { return ideal_.size(); }
  /// The rig with every camera undistorted: same poses, same intrinsics, k1 = k2 = 0.
  [[nodiscard]] const Rig& ideal_rig() const { return ideal_; }
  /// Raw pixel that ideal pixel (u, v) of camera `cam` samples.
  [[nodiscard]] Vec2 source_pixel(std::size_t cam, int u, int v) const;

  /// Raw 8-bit image (1, 3 or 4 channels) -> rectified match image. Throws evg::ShapeError if
  /// the image size differs from the calibration.
  [[nodiscard]] MatchImage rectify(std::size_t cam, const ImageU8& raw, int border,
                                   bool colour) const;
  /// The same through another remap table of camera `cam` (corrected_map's layout).
  [[nodiscard]] MatchImage rectify(std::size_t cam, const ImageU8& raw, int border, bool colour,
                                   const std::vector<float>& map) const;

  /// Camera `cam`'s remap table with the ideal image moved by a correction field: ideal pixel
  /// p samples the raw pixel that ideal pixel p + shift(p) samples (the rubber sheet).
  [[nodiscard]] std::vector<float> corrected_map(
      std::size_t cam, const std::function<Vec2(const Vec2&)>& shift) const;
  /// Raw -> rectified 8-bit RGB (for pictures and checks).
  [[nodiscard]] ImageU8 rectify_u8(std::size_t cam, const ImageU8& raw) const;

 private:
  Rig raw_;
  Rig ideal_;
  std::vector<std::vector<float>> maps_;  ///< per camera: x, y source pixel per ideal pixel
};

}  // namespace evg::mapper
