#pragma once
// A simulated camera's response to linear irradiance: slight asymmetric lens blur, per-channel
// gamma c' = 1 - (1 - c)^gamma (the Moravec report's colour-response model), sensor noise, 8-bit
// quantisation. Each stage is off at its neutral value (sigma 0, gamma 1).
#include <cstdint>
#include <string>
#include <vector>

#include "evg/core/image.hpp"
#include "evg/io/dataset.hpp"

namespace evg::sim {

/// Separable Gaussian blur, sigma per axis [px] (0 = that axis untouched); edges clamp, so a
/// constant image stays constant. Any channel count.
[[nodiscard]] ImageF gaussian_blur(const ImageF& image, double sigma_x_px, double sigma_y_px);

/// The normalised 1D Gaussian kernel gaussian_blur() uses: radius ceil(3 sigma), 2r+1 taps.
[[nodiscard]] std::vector<float> gaussian_kernel(double sigma_px);

/// c' = 1 - (1 - c)^gamma per channel (3-channel images), after clamping c to [0, 1].
void apply_gamma(ImageF& image, const Vec3& gamma);

/// Standard normal sample number `index` of stream `seed`: a counter-based hash, so the value
/// of a pixel never depends on which thread computed it.
[[nodiscard]] double gaussian_noise(std::uint64_t seed, std::uint64_t index);

/// Adds N(0, sigma) grey levels [1/255] of noise per sample (sigma 0: none), then rounds to
/// 8 bits with clamping. Deterministic for a given seed.
[[nodiscard]] ImageU8 quantize(const ImageF& image, double noise_sigma_grey, std::uint64_t seed);

/// The whole chain: blur, gamma, noise, quantisation.
[[nodiscard]] ImageU8 apply_camera_response(const ImageF& linear,
                                            const io::CameraImperfections& response,
                                            std::uint64_t noise_seed);

/// Throws evg::InputError naming the field when a response value is out of range
/// (gamma in (0, 10], sigmas in [0, 50]).
void validate_response(const io::CameraImperfections& response,
                       const std::string& where = "camera response");

}  // namespace evg::sim
