// The gamma curve and the colour correction that inverts it: a camera's response applied and
// then corrected gives the reference's levels back; gammas of 1 change nothing; bad gammas are
// refused naming the key and camera.
#include "evg/core/colour_gamma.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "evg/core/error.hpp"

namespace evg {
namespace {

TEST(ColourGamma, CurveHasTheReportsForm) {
  EXPECT_DOUBLE_EQ(gamma_curve(0.5, 2.0), 0.75);  // 1 - 0.5^2
  EXPECT_DOUBLE_EQ(gamma_curve(0.0, 1.7), 0.0);
  EXPECT_DOUBLE_EQ(gamma_curve(1.0, 0.6), 1.0);
  EXPECT_DOUBLE_EQ(gamma_curve(1.5, 0.6), 1.0);  // clamped
}

TEST(ColourGamma, CorrectionUndoesTheCamerasResponse) {
  const Vec3 gamma(0.7, 1.0, 1.4);
  ImageU8 reference(256, 1, 3), camera(256, 1, 3);
  for (int x = 0; x < 256; ++x)
    for (int c = 0; c < 3; ++c) {
      reference.at(x, 0, c) = std::uint8_t(x);
      camera.at(x, 0, c) = std::uint8_t(std::lround(255.0 * gamma_curve(x / 255.0, gamma[c])));
    }
  ImageU8 corrected = camera;
  correct_colour(corrected, gamma);
  int worst = 0;
  for (std::size_t i = 0; i < corrected.data.size(); ++i)
    worst = std::max(worst, std::abs(int(corrected.data[i]) - int(reference.data[i])));
  // Two roundings to whole grey levels; where the camera's curve is flat (gamma > 1 near
  // white) one camera level spans a few reference levels.
  EXPECT_LE(worst, 3);
  for (int x = 0; x < 256; ++x) EXPECT_EQ(corrected.at(x, 0, 1), x);  // gamma 1: untouched
  ImageU8 same = camera;
  correct_colour(same, Vec3(1, 1, 1));
  EXPECT_EQ(same.data, camera.data);
  ImageU8 grey(4, 4, 1);
  EXPECT_THROW(correct_colour(grey, gamma), ShapeError);
}

TEST(ColourGamma, TableIsMonotoneAndKeepsTheEnds) {
  for (double g : {0.5, 1.3, 3.0}) {
    const auto t = gamma_correction_table(g);
    EXPECT_EQ(t[0], 0);
    EXPECT_EQ(t[255], 255);
    for (int i = 1; i < 256; ++i) EXPECT_GE(t[i], t[i - 1]) << g;
  }
}

TEST(ColourGamma, BadGammasAreRefusedNamingTheCamera) {
  validate_colour_gammas({{1, 1, 1}, {0.5, 2.0, 9.9}}, "c.json", "colour.gamma");
  for (double bad : {0.0, -1.0, 0.05, 10.5, std::numeric_limits<double>::quiet_NaN()}) {
    try {
      validate_colour_gammas({{1, 1, 1}, {1, bad, 1}}, "c.json", "colour.gamma");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "colour.gamma[1]") << bad;
      EXPECT_EQ(e.file(), "c.json");
    }
  }
}

}  // namespace
}  // namespace evg
