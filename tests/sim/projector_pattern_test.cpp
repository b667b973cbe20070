// The projector's mottled pattern: contrast, seeding, blob size, frustum lookup, validation.
#include <gtest/gtest.h>

#include <cmath>

#include "evg/core/error.hpp"
#include "evg/sim/projector.hpp"

namespace evg::sim {
namespace {

ProjectorParams small_params(double blob_px, std::uint64_t seed = 7) {
  ProjectorParams p;
  p.pattern_px = 256;
  p.blob_px = blob_px;
  p.seed = seed;
  return p;
}

// Normalised autocorrelation of the pattern at a horizontal lag [pattern px].
double correlation_at(const ImageF& img, int lag) {
  double mean = 0;
  for (float v : img.data) mean += v;
  mean /= double(img.data.size());
  double cov = 0, var = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x + lag < img.width; ++x) {
      const double a = img.at(x, y) - mean, b = img.at(x + lag, y) - mean;
      cov += a * b, var += a * a;
    }
  return cov / var;
}

TEST(ProjectorPattern, HighContrastBlobsInUnitRange) {
  const ProjectorPattern pattern(small_params(2.0));
  const ImageF& img = pattern.image();
  EXPECT_EQ(img.width, 256);
  EXPECT_EQ(img.height, int(std::lround(256 * std::tan(0.6) / std::tan(0.7))));
  double sum = 0, sum2 = 0;
  for (float v : img.data) {
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f);
    sum += v, sum2 += double(v) * v;
  }
  const double n = double(img.data.size()), mean = sum / n;
  EXPECT_NEAR(mean, 0.5, 0.03);
  EXPECT_GT(std::sqrt(sum2 / n - mean * mean), 0.3);  // mostly near black or white
}

TEST(ProjectorPattern, FixedBySeed) {
  EXPECT_EQ(ProjectorPattern(small_params(2.0, 3)).image().data,
            ProjectorPattern(small_params(2.0, 3)).image().data);
  EXPECT_NE(ProjectorPattern(small_params(2.0, 3)).image().data,
            ProjectorPattern(small_params(2.0, 4)).image().data);
}

TEST(ProjectorPattern, BlobSizeFollowsTheParameter) {
  const ImageF fine = ProjectorPattern(small_params(1.0)).image();
  const ImageF coarse = ProjectorPattern(small_params(4.0)).image();
  // A Gaussian-smoothed field stays correlated over about its sigma, then decorrelates.
  EXPECT_GT(correlation_at(coarse, 2), 0.6);
  EXPECT_LT(correlation_at(fine, 2), 0.4);
  EXPECT_LT(std::abs(correlation_at(fine, 6)), 0.1);
  EXPECT_LT(std::abs(correlation_at(coarse, 20)), 0.1);
}

TEST(ProjectorPattern, SamplesThroughItsPinholeAndNothingOutside) {
  const ProjectorPattern pattern(small_params(2.0));
  const ImageF& img = pattern.image();
  const float fx = float(0.5 * img.width / std::tan(0.7));
  // The ray through pattern pixel (10, 20) reads that pixel.
  const float cx = 0.5f * (img.width - 1), cy = 0.5f * (img.height - 1);
  const Eigen::Vector3f p((10 - cx) / fx * 2.0f, (20 - cy) / fx * 2.0f, 2.0f);
  EXPECT_NEAR(pattern.sample(p), img.at(10, 20), 1e-4f);
  // Halfway between two pixels: their mean.
  const Eigen::Vector3f q((10.5f - cx) / fx, (20 - cy) / fx, 1.0f);
  EXPECT_NEAR(pattern.sample(q), 0.5f * (img.at(10, 20) + img.at(11, 20)), 1e-4f);
  EXPECT_EQ(pattern.sample(Eigen::Vector3f(0, 0, -1)), 0.0f);               // behind
  EXPECT_EQ(pattern.sample(Eigen::Vector3f(std::tan(0.75f), 0, 1)), 0.0f);  // beyond hfov/2
  EXPECT_EQ(pattern.sample(Eigen::Vector3f(0, std::tan(0.65f), 1)), 0.0f);  // beyond vfov/2
  EXPECT_GT(pattern.sample(Eigen::Vector3f(std::tan(0.68f), 0, 1)), 0.0f);
}

TEST(ProjectorPattern, RejectsBadParametersNamingTheKey) {
  ProjectorParams p = small_params(2.0);
  p.blob_px = 0.0;
  try {
    ProjectorPattern pattern(p);
    FAIL() << "blob 0 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "blob_px");
  }
  p = small_params(2.0);
  p.hfov_rad = -1;
  EXPECT_THROW(validate_projector(p), InputError);
  p = small_params(2.0);
  p.pattern_px = 4;
  EXPECT_THROW(validate_projector(p), InputError);
}

}  // namespace
}  // namespace evg::sim
