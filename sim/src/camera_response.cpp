#include "evg/sim/camera_response.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "evg/core/error.hpp"

namespace evg::sim {
namespace {

// Blurs along x (step 1 pixel) or y (step one row) with edge clamping.
void convolve_axis(const ImageF& in, ImageF& out, const std::vector<float>& kernel, bool along_x) {
  const int r = int(kernel.size() / 2);
  const int w = in.width, h = in.height, c = in.channels;
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      for (int ch = 0; ch < c; ++ch) {
        float sum = 0.0f;
        for (int k = -r; k <= r; ++k) {
          const int xs = along_x ? std::clamp(x + k, 0, w - 1) : x;
          const int ys = along_x ? y : std::clamp(y + k, 0, h - 1);
          sum += kernel[std::size_t(k + r)] * in.at(xs, ys, ch);
        }
        out.at(x, y, ch) = sum;
      }
    }
  });
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Box-Muller: both outputs of one hashed pair of 32-bit uniforms (samples 2k and 2k + 1).
std::pair<double, double> gaussian_pair(std::uint64_t seed, std::uint64_t pair_index) {
  const std::uint64_t bits = splitmix64(seed ^ splitmix64(pair_index));
  const double u1 = (double(bits >> 32) + 0.5) * 0x1.0p-32;
  const double u2 = (double(bits & 0xFFFFFFFFull) + 0.5) * 0x1.0p-32;
  const double radius = std::sqrt(-2.0 * std::log(u1));
  return {radius * std::cos(2.0 * M_PI * u2), radius * std::sin(2.0 * M_PI * u2)};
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
    convolve_axis(result, scratch, gaussian_kernel(sigma_x), true);
    std::swap(result, scratch);
  }
  if (sigma_y > 0) {
    convolve_axis(result, scratch, gaussian_kernel(sigma_y), false);
    std::swap(result, scratch);
  }
  return result;
}

void apply_gamma(ImageF& image, const Vec3& gamma) {
  if (image.channels != 3)
    throw ShapeError("apply_gamma: needs 3 channels, got " + std::to_string(image.channels));
  const bool identity = gamma == Vec3(1, 1, 1);
  for (std::size_t i = 0; i < image.data.size(); ++i) {
    const float c = std::clamp(image.data[i], 0.0f, 1.0f);
    image.data[i] = identity ? c : float(1.0 - std::pow(1.0 - c, gamma[int(i % 3)]));
  }
}

double gaussian_noise(std::uint64_t seed, std::uint64_t index) {
  const auto pair = gaussian_pair(seed, index >> 1);
  return (index & 1) ? pair.second : pair.first;
}

ImageU8 quantize(const ImageF& image, double sigma, std::uint64_t seed) {
  ImageU8 out(image.width, image.height, image.channels);
  const std::size_t row = std::size_t(image.width) * image.channels;
  tbb::parallel_for(0, image.height, [&](int y) {
    const std::size_t begin = std::size_t(y) * row, end = begin + row;
    std::pair<double, double> noise{0, 0};
    for (std::size_t i = begin; i < end; ++i) {
      if (sigma > 0 && ((i & 1) == 0 || i == begin)) noise = gaussian_pair(seed, i >> 1);
      const double n = (i & 1) ? noise.second : noise.first;
      const double v = 255.0 * image.data[i] + sigma * n;
      out.data[i] = std::uint8_t(std::clamp(std::lround(v), 0L, 255L));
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
