// Colour calibration by gamma curves: the least-squares fit on exact and on noisy samples with
// outliers, bad parameters, and the whole path on a rendered corridor whose three cameras have
// known per-channel gammas (the fit must recover each camera's gamma over the reference's).
#include "evg/calibrate/colour_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "evg/core/colour_gamma.hpp"
#include "evg/core/error.hpp"
#include "evg/stereo/stereo.hpp"
#include "evg/testing/stereo_synthetic.hpp"

namespace evg::mapper {
namespace {

std::vector<ColourPair> exact_pairs(double gamma, int n) {
  std::vector<ColourPair> pairs;
  for (int i = 0; i < n; ++i) {
    const double x = 0.05 + 0.9 * i / (n - 1);
    pairs.push_back({float(x), float(gamma_curve(x, gamma))});
  }
  return pairs;
}

TEST(FitGamma, RecoversTheCurveThroughExactPairs) {
  for (double gamma : {0.6, 1.0, 1.37, 2.5})
    EXPECT_NEAR(fit_gamma(exact_pairs(gamma, 200)), gamma, 1e-4) << gamma;
  EXPECT_EQ(fit_gamma({}), 1.0);
}

TEST(FitColourGammas, TrimsOutliersAndLeavesChannelsWithTooFewSamplesAlone) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0 / 255.0);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  ColourSamples samples(3);
  for (int i = 0; i < 2000; ++i) {
    const double x = u(rng);
    samples[1][0].push_back({float(x), float(gamma_curve(x, 0.8) + noise(rng))});
  }
  for (int i = 0; i < 200; ++i)  // a tenth of points seen as something else
    samples[1][0].push_back({float(u(rng)), float(u(rng))});
  samples[2][1] = exact_pairs(1.3, 20);  // below min_samples
  ColourCalibrationParams params;
  ColourSamples kept;
  const io::ColourCalibration fit = fit_colour_gammas(samples, params, &kept);
  EXPECT_NEAR(fit.gamma[1][0], 0.8, 0.005);
  EXPECT_LE(fit.samples[1][0], 2000 + 20);  // nearly every outlier trimmed
  EXPECT_GE(fit.samples[1][0], 1900);
  EXPECT_LT(fit.rms_grey[1][0], 1.5);
  EXPECT_EQ(kept[1][0].size(), std::size_t(fit.samples[1][0]));
  EXPECT_EQ(fit.gamma[2][1], 1.0);  // too few to correct by
  EXPECT_EQ(fit.samples[2][1], 0);
  EXPECT_EQ(fit.gamma[0], Vec3(1, 1, 1));  // the reference
  EXPECT_EQ(fit.reference_camera, 0);
}

TEST(ColourCalibrationParams, BadValuesAreRefusedNamingTheKey) {
  auto key_of = [](const ColourCalibrationParams& p) {
    try {
      p.validate();
    } catch (const InputError& e) {
      return e.key();
    }
    return std::string("accepted");
  };
  ColourCalibrationParams p;
  EXPECT_EQ(key_of(p), "accepted");
  p.max_patch_std_grey = 0;
  EXPECT_EQ(key_of(p), "max_patch_std_grey");
  p = {};
  p.saturation_grey = 200;
  EXPECT_EQ(key_of(p), "saturation_grey");
  p = {};
  p.views = 0;
  EXPECT_EQ(key_of(p), "views");
  p = {};
  p.reference_camera = 5;  // only a rig can tell
  EXPECT_THROW((void)fit_colour_gammas(ColourSamples(3), p), InputError);
}

/// The camera's response applied to a rendered 8-bit image: c' = 1 - (1 - c)^gamma per channel.
void apply_response(ImageU8& image, const Vec3& gamma) {
  for (std::size_t i = 0; i < image.data.size(); ++i)
    image.data[i] =
        std::uint8_t(std::lround(255.0 * gamma_curve(image.data[i] / 255.0, gamma[int(i % 3)])));
}

TEST(ColourCalibration, RenderedCorridorWithKnownGammasIsRecovered) {
  const Rig rig = small_equilateral_rig();
  const std::vector<Vec3> gammas = {{0.9, 1.15, 1.0}, {1.2, 0.8, 1.05}, {0.85, 1.0, 1.3}};
  // The textured shot (projector-like mottle) ranges the points; the plain shot of the same
  // planes has smooth colour that varies over metres, with a hard edge where planes meet.
  SyntheticScene textured = SyntheticScene::corridor(-0.5, 4.0, 1.0);
  for (SyntheticPlane& p : textured.planes) p.texture_cell_m = 0.03;
  SyntheticScene plain = SyntheticScene::corridor(-0.5, 4.0, 1.0);
  for (std::size_t i = 0; i < plain.planes.size(); ++i) {
    plain.planes[i].texture_cell_m = 1.5;
    plain.planes[i].seed = std::uint32_t(11 + i);
  }
  ColourCalibrationParams params;
  params.stereo.max_features = 1500;
  const StereoRanger ranger(rig, params.stereo);
  ColourSamples samples(3);
  for (double yaw : {0.0, 0.44, -0.44}) {
    Pose T = Pose::Identity();
    T.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3::UnitY()))
                     .toRotationMatrix();
    std::vector<ImageU8> images = render_synthetic(plain, rig, T).images;
    for (int c = 0; c < 3; ++c) apply_response(images[c], gammas[c]);
    const auto features = ranger.range_images(render_synthetic(textured, rig, T).images, T, "v");
    add_colour_samples(rig, images, features.features, T, params, samples);
  }
  const io::ColourCalibration fit = fit_colour_gammas(samples, params);
  // Tolerance 0.01 in gamma: about 1.5 grey levels at mid-grey, what 8-bit rounding of the
  // rendered and then gamma-mapped image leaves in patch means.
  for (int c = 1; c < 3; ++c)
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(fit.gamma[c][ch], gammas[c][ch] / gammas[0][ch], 0.01)
          << "camera " << c << " channel " << ch;
      EXPECT_GT(fit.samples[c][ch], 300) << "camera " << c << " channel " << ch;
    }
}

}  // namespace
}  // namespace evg::mapper
