#pragma once
// The Moravec report's one-parameter colour response between cameras: with intensities in
// [0, 1], a camera shows c' = 1 - (1 - c)^gamma where the reference camera shows c, per colour
// channel (docs/calibration.md, "Colour"). Correcting an image applies the inverse curve,
// gamma -> 1 / gamma, so that its pixels read as the reference camera's would.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "evg/core/image.hpp"
#include "evg/core/pose.hpp"

namespace evg {

/// 1 - (1 - c)^gamma, c clamped to [0, 1].
[[nodiscard]] double gamma_curve(double c, double gamma);

/// The 256 grey levels of an 8-bit channel through the inverse curve of `gamma`, rounded.
[[nodiscard]] std::array<std::uint8_t, 256> gamma_correction_table(double gamma);

/// Corrects an 8-bit RGB image of a camera whose response relative to the reference is
/// `gamma` per channel, in place. Gammas of exactly 1 leave the image unchanged. Throws
/// evg::ShapeError for an image that is not 3-channel.
void correct_colour(ImageU8& image, const Vec3& gamma);

/// Throws evg::InputError naming `file` and `key` (and the camera's index) unless every gamma is
/// finite and in [kMinColourGamma, kMaxColourGamma].
inline constexpr double kMinColourGamma = 0.1, kMaxColourGamma = 10.0;
void validate_colour_gammas(const std::vector<Vec3>& gammas, const std::string& file,
                            const std::string& key);

}  // namespace evg
