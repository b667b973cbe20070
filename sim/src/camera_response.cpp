#include "evg/sim/camera_response.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "evg/core/error.hpp"

namespace evg::sim {
namespace {

// Blurs along x with edge clamping: each row is padded with its end samples, then every
// output sample is a plain dot product (vectorisable, no per-tap bounds checks).
void convolve_rows(const ImageF& in, ImageF& out, const std::vector<float>& kernel) {
  const int r = int(kernel.size() / 2), c = in.channels, n = in.width * c;
  tbb::parallel_for(0, in.height, [&](int y) {
    std::vector<float> padded(std::size_t(n + 2 * r * c));
    const float* row = in.row(y);
    for (int i = 0; i < r * c; ++i) {
      padded[std::size_t(i)] = row[i % c];
      padded[std::size_t(n + r * c + i)] = row[n - c + i % c];
    }
    std::copy(row, row + n, padded.begin() + r * c);
    float* dst = out.row(y);
    for (int i = 0; i < n; ++i) dst[i] = 0.0f;
    for (int k = 0; k <= 2 * r; ++k) {
      const float w = kernel[std::size_t(k)];
      const float* src = padded.data() + k * c;
      for (int i = 0; i < n; ++i) dst[i] += w * src[i];
    }
  });
}

// Blurs along y: each output row is a weighted sum of whole input rows, clamped at the ends.
void convolve_columns(const ImageF& in, ImageF& out, const std::vector<float>& kernel) {
  const int r = int(kernel.size() / 2), n = in.width * in.channels;
  tbb::parallel_for(0, in.height, [&](int y) {
    float* dst = out.row(y);
    for (int i = 0; i < n; ++i) dst[i] = 0.0f;
    for (int k = -r; k <= r; ++k) {
      const float w = kernel[std::size_t(k + r)];
      const float* src = in.row(std::clamp(y + k, 0, in.height - 1));
      for (int i = 0; i < n; ++i) dst[i] += w * src[i];
    }
  });
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Box-Muller: both outputs of one hashed pair of 32-bit uniforms (samples 2k and 2k + 1), in
// float: noise of a few grey levels needs no more precision, and it is twice as fast.
std::pair<float, float> gaussian_pair(std::uint64_t seed, std::uint64_t pair_index) {
  const std::uint64_t bits = splitmix64(seed ^ splitmix64(pair_index));
  const float u1 = (float(bits >> 40) + 0.5f) * 0x1.0p-24f;  // (0, 1), never 0
  const float u2 = float((bits >> 8) & 0xFFFFFFu) * 0x1.0p-24f;
  const float radius = std::sqrt(-2.0f * std::log(u1));
  const float angle = 6.2831853f * u2;
  return {radius * std::cos(angle), radius * std::sin(angle)};
}

}  // namespace

std::vector<float> gaussian_kernel(double sigma) {
  if (!(sigma > 0)) return {1.0f};
  const int r = std::max(1, int(std::ceil(3.0 * sigma)));
  std::vector<float> k(std::size_t(2 * r + 1));
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += std::exp(-0.5 * i * i / (sigma * sigma));
  for (int i = -r; i <= r; ++i)
    k[std::size_t(i + r)] = float(std::exp(-0.5 * i * i / (sigma * sigma)) / sum);
  return k;
}

ImageF gaussian_blur(const ImageF& image, double sigma_x, double sigma_y) {
  ImageF result = image;
  if (image.empty()) return result;
  ImageF scratch(image.width, image.height, image.channels);
  if (sigma_x > 0) {
    convolve_rows(result, scratch, gaussian_kernel(sigma_x));
    std::swap(result, scratch);
  }
  if (sigma_y > 0) {
    convolve_columns(result, scratch, gaussian_kernel(sigma_y));
    std::swap(result, scratch);
  }
  return result;
}

void apply_gamma(ImageF& image, const Vec3& gamma) {
  if (image.channels != 3)
    throw ShapeError("apply_gamma: needs 3 channels, got " + std::to_string(image.channels));
  const bool identity = gamma == Vec3(1, 1, 1);
  const float g[3] = {float(gamma[0]), float(gamma[1]), float(gamma[2])};
  const std::size_t row = std::size_t(image.width) * 3;
  tbb::parallel_for(0, image.height, [&](int y) {
    float* v = image.data.data() + std::size_t(y) * row;
    for (std::size_t i = 0; i < row; ++i) {
      const float c = std::clamp(v[i], 0.0f, 1.0f);
      v[i] = identity ? c : 1.0f - std::pow(1.0f - c, g[i % 3]);
    }
  });
}

double gaussian_noise(std::uint64_t seed, std::uint64_t index) {
  const auto pair = gaussian_pair(seed, index >> 1);
  return (index & 1) ? pair.second : pair.first;
}

ImageU8 quantize(const ImageF& image, double sigma, std::uint64_t seed) {
  ImageU8 out(image.width, image.height, image.channels);
  const std::size_t row = std::size_t(image.width) * image.channels;
  const float sigma_f = float(sigma);
  tbb::parallel_for(0, image.height, [&](int y) {
    const std::size_t begin = std::size_t(y) * row, end = begin + row;
    std::pair<float, float> noise{0, 0};
    for (std::size_t i = begin; i < end; ++i) {
      if (sigma > 0 && ((i & 1) == 0 || i == begin)) noise = gaussian_pair(seed, i >> 1);
      const float n = (i & 1) ? noise.second : noise.first;
      const float v = 255.0f * image.data[i] + sigma_f * n;
      out.data[i] = std::uint8_t(std::clamp(v, 0.0f, 255.0f) + 0.5f);  // round to nearest
    }
  });
  return out;
}

ImageU8 apply_camera_response(const ImageF& linear, const io::CameraImperfections& response,
                              std::uint64_t noise_seed) {
  validate_response(response);
  ImageF blurred = gaussian_blur(linear, response.blur_x_px, response.blur_y_px);
  if (blurred.channels == 3) apply_gamma(blurred, response.gamma);
  return quantize(blurred, response.noise_sigma, noise_seed);
}

void validate_response(const io::CameraImperfections& r, const std::string& where) {
  auto bad = [&](const char* key, double v, const char* range) {
    throw InputError(where, 0, key,
                     "must be in " + std::string(range) + ", got " + std::to_string(v));
  };
  for (int c = 0; c < 3; ++c)
    if (!(r.gamma[c] > 0 && r.gamma[c] <= 10)) bad("gamma", r.gamma[c], "(0, 10]");
  if (!(r.noise_sigma >= 0 && r.noise_sigma <= 50)) bad("noise_sigma", r.noise_sigma, "[0, 50]");
  if (!(r.blur_x_px >= 0 && r.blur_x_px <= 50)) bad("blur_x_px", r.blur_x_px, "[0, 50]");
  if (!(r.blur_y_px >= 0 && r.blur_y_px <= 50)) bad("blur_y_px", r.blur_y_px, "[0, 50]");
}

}  // namespace evg::sim
