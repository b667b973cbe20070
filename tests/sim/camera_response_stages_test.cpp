// Camera response: gamma curve, blur, noise statistics, quantisation, validation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "evg/core/error.hpp"
#include "evg/sim/camera_response.hpp"

namespace evg::sim {
namespace {

ImageF ramp(int w, int h, int c) {
  ImageF img(w, h, c);
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = float(i % 97) / 96.0f;
  return img;
}

// Direct 2D convolution with the same kernels and edge clamping: what the separable blur
// must equal.
ImageF blur_reference(const ImageF& in, double sx, double sy) {
  const auto kx = gaussian_kernel(sx), ky = gaussian_kernel(sy);
  const int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
  ImageF out(in.width, in.height, in.channels);
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x)
      for (int c = 0; c < in.channels; ++c) {
        double sum = 0;
        for (int j = -ry; j <= ry; ++j)
          for (int i = -rx; i <= rx; ++i)
            sum +=
                kx[i + rx] * ky[j + ry] *
                in.at(std::clamp(x + i, 0, in.width - 1), std::clamp(y + j, 0, in.height - 1), c);
        out.at(x, y, c) = float(sum);
      }
  return out;
}

TEST(Gamma, OneIsIdentity) {
  ImageF img = ramp(13, 7, 3);
  const ImageF before = img;
  apply_gamma(img, Vec3(1, 1, 1));
  EXPECT_EQ(img.data, before.data);
}

TEST(Gamma, MatchesTheSeedCurvePerChannel) {
  ImageF img = ramp(11, 5, 3);
  const ImageF before = img;
  const Vec3 gamma(0.8, 1.0, 1.25);
  apply_gamma(img, gamma);
  for (std::size_t i = 0; i < img.data.size(); ++i) {
    const double c = before.data[i];
    EXPECT_NEAR(img.data[i], 1.0 - std::pow(1.0 - c, gamma[int(i % 3)]), 1e-6) << i;
  }
  // gamma > 1 brightens mid-tones, < 1 darkens them; 0 and 1 stay fixed.
  ImageF mid(1, 1, 3, 0.5f);
  apply_gamma(mid, gamma);
  EXPECT_LT(mid.data[0], 0.5f);
  EXPECT_GT(mid.data[2], 0.5f);
  ImageF ends(2, 1, 3);
  for (int c = 0; c < 3; ++c) ends.at(1, 0, c) = 1.0f;
  apply_gamma(ends, gamma);
  for (int c = 0; c < 3; ++c) {
    EXPECT_FLOAT_EQ(ends.at(0, 0, c), 0.0f);
    EXPECT_FLOAT_EQ(ends.at(1, 0, c), 1.0f);
  }
}

TEST(Gamma, ClampsOverexposureInsteadOfProducingNaN) {
  ImageF img(2, 1, 3);
  for (int c = 0; c < 3; ++c) img.at(0, 0, c) = 1.7f, img.at(1, 0, c) = -0.2f;
  apply_gamma(img, Vec3(0.8, 1.2, 1.0));
  for (int c = 0; c < 3; ++c) {
    EXPECT_FLOAT_EQ(img.at(0, 0, c), 1.0f);
    EXPECT_FLOAT_EQ(img.at(1, 0, c), 0.0f);
  }
}

TEST(Blur, ConstantImageStaysConstant) {
  const ImageF flat(40, 30, 3, 0.37f);
  const ImageF out = gaussian_blur(flat, 0.6, 1.7);
  for (float v : out.data) EXPECT_NEAR(v, 0.37f, 1e-6f);
}

TEST(Blur, ZeroSigmaLeavesTheImageUntouched) {
  const ImageF img = ramp(20, 10, 3);
  EXPECT_EQ(gaussian_blur(img, 0, 0).data, img.data);
}

TEST(Blur, SpreadsAPointByTheStatedSigmaPerAxis) {
  ImageF point(61, 61, 1, 0.0f);
  point.at(30, 30) = 1.0f;
  const double sx = 1.6, sy = 0.8;
  const ImageF out = gaussian_blur(point, sx, sy);
  double mass = 0, mx = 0, my = 0, vx = 0, vy = 0;
  for (int y = 0; y < 61; ++y)
    for (int x = 0; x < 61; ++x) {
      const double w = out.at(x, y);
      mass += w, mx += w * x, my += w * y;
      vx += w * (x - 30) * (x - 30), vy += w * (y - 30) * (y - 30);
    }
  EXPECT_NEAR(mass, 1.0, 1e-5);
  EXPECT_NEAR(mx / mass, 30.0, 1e-5);
  EXPECT_NEAR(my / mass, 30.0, 1e-5);
  EXPECT_NEAR(std::sqrt(vx / mass), sx, 0.03 * sx);
  EXPECT_NEAR(std::sqrt(vy / mass), sy, 0.03 * sy);
}

TEST(Blur, SeparableEqualsDirectConvolution) {
  ImageF img(23, 17, 3);
  for (std::size_t i = 0; i < img.data.size(); ++i)
    img.data[i] = float(0.5 + 0.5 * gaussian_noise(3, i) / 3.0);
  const ImageF fast = gaussian_blur(img, 0.9, 2.2);
  const ImageF slow = blur_reference(img, 0.9, 2.2);
  for (std::size_t i = 0; i < img.data.size(); ++i) EXPECT_NEAR(fast.data[i], slow.data[i], 1e-5);
}

TEST(Noise, IsStandardNormal) {
  const int n = 200000;
  double sum = 0, sum2 = 0;
  int within_one = 0;
  for (int i = 0; i < n; ++i) {
    const double g = gaussian_noise(42, std::uint64_t(i));
    sum += g, sum2 += g * g;
    within_one += std::abs(g) < 1.0;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.015);
  EXPECT_NEAR(double(within_one) / n, 0.6827, 0.005);
}

TEST(Noise, QuantisedImageHasTheStatedSigma) {
  const double sigma = 1.5;
  const ImageF grey(200, 150, 3, 0.5f);  // 127.5 grey levels: rounding is symmetric here
  const ImageU8 out = quantize(grey, sigma, 99);
  double sum = 0, sum2 = 0;
  for (auto v : out.data) sum += v, sum2 += double(v) * v;
  const double n = double(out.data.size()), mean = sum / n;
  EXPECT_NEAR(mean, 127.5, 0.03);
  // Rounding to integers adds the variance of a uniform step, 1/12.
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), std::sqrt(sigma * sigma + 1.0 / 12), 0.03);
}

TEST(Noise, SameSeedSameBytesOtherSeedOtherBytes) {
  const ImageF img = ramp(64, 48, 3);
  EXPECT_EQ(quantize(img, 2.0, 5).data, quantize(img, 2.0, 5).data);
  EXPECT_NE(quantize(img, 2.0, 5).data, quantize(img, 2.0, 6).data);
}

TEST(Quantize, WithoutNoiseRoundsToTheNearestGreyLevel) {
  ImageF img(256, 1, 1);
  for (int k = 0; k < 256; ++k) img.at(k, 0) = float(k / 255.0 + 0.3 / 255.0);
  const ImageU8 out = quantize(img, 0.0, 1);
  for (int k = 0; k < 256; ++k) EXPECT_EQ(out.at(k, 0), k);
  ImageF over(2, 1, 1);
  over.at(0, 0) = 2.0f, over.at(1, 0) = -1.0f;
  const ImageU8 clamped = quantize(over, 0.0, 1);
  EXPECT_EQ(clamped.at(0, 0), 255);
  EXPECT_EQ(clamped.at(1, 0), 0);
}

TEST(CameraResponse, AllOffIsPlainQuantisation) {
  const ImageF img = ramp(30, 20, 3);
  const io::CameraImperfections off;
  EXPECT_EQ(apply_camera_response(img, off, 1).data, quantize(img, 0.0, 1).data);
}

TEST(CameraResponse, RejectsBadValuesNamingTheField) {
  io::CameraImperfections bad;
  bad.gamma = Vec3(1, 0, 1);
  try {
    validate_response(bad, "cam1");
    FAIL() << "gamma 0 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "gamma");
    EXPECT_EQ(e.file(), "cam1");
  }
  io::CameraImperfections noisy;
  noisy.noise_sigma = -1;
  EXPECT_THROW(validate_response(noisy), InputError);
  io::CameraImperfections blurry;
  blurry.blur_y_px = std::nan("");
  EXPECT_THROW(apply_camera_response(ImageF(4, 4, 3), blurry, 0), InputError);
}

}  // namespace
}  // namespace evg::sim
