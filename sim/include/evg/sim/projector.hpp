#pragma once
// The rig's textured-light projector (the Moravec report's "laser light mottler"): a fixed, seeded
// mottled pattern cast through a pinhole from the projector's optical frame (x right, y down,
// z forward), so that blank walls carry texture for stereo in the textured images.
#include <cstdint>
#include <string>
#include <vector>

#include "evg/core/image.hpp"
#include "evg/core/pose.hpp"
#include "evg/sim/world.hpp"

namespace evg::sim {

/// Throws evg::InputError naming the field (fields of view in (0, 3], pattern 16..8192 px,
/// blob 0.5..64 px, intensity >= 0).
void validate_projector(const ProjectorParams& params, const std::string& where = "projector");

class ProjectorPattern {
 public:
  /// Builds the pattern: seeded white noise smoothed by a Gaussian of sigma `blob_px`, mapped
  /// through a soft threshold to high-contrast blobs in [0, 1] with mean about 0.5.
  explicit ProjectorPattern(const ProjectorParams& params);

  /// Relative intensity [0, 1] cast in the direction of `p_projector` (optical frame);
  /// 0 behind the projector or outside its field. Bilinear between pattern pixels.
  [[nodiscard]] float sample(const Eigen::Vector3f& p_projector) const;

  [[nodiscard]] const ImageF& image() const { return image_; }
  [[nodiscard]] const ProjectorParams& params() const { return params_; }
  /// True when `other` would build the same pattern and frustum.
  [[nodiscard]] bool same_pattern(const ProjectorParams& other) const;

 private:
  ProjectorParams params_;
  ImageF image_;                             ///< one channel
  float fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0;  ///< pinhole of the pattern [pattern px]
};

}  // namespace evg::sim
