// Rectification: a distorted render, undistorted through the remap table, matches the ideal
// render of the same scene; the table inverts the distortion; bad images are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "evg/core/error.hpp"
#include "evg/stereo/rectify.hpp"
#include "evg/testing/stereo_synthetic.hpp"

namespace evg::mapper {
namespace {

Rig rig_with_distortion(double k1, double k2) {
  EquilateralRigParams p;
  p.width = 200;
  p.height = 150;
  Rig rig = make_equilateral_rig(p);
  for (auto& c : rig.cameras) c.model.k1 = k1, c.model.k2 = k2;
  return rig;
}

TEST(Rectify, UndistortedRenderMatchesIdealRender) {
  const Rig distorted = rig_with_distortion(-0.12, 0.03);
  const Rig ideal = rig_with_distortion(0, 0);
  const auto scene = SyntheticScene::wall(2.0, 0.03);  // coarse texture: bilinear is exact enough
  const auto raw = render_synthetic(scene, distorted, Pose::Identity());
  const auto truth = render_synthetic(scene, ideal, Pose::Identity());
  const Rectifier rect(distorted);
  const ImageU8 out = rect.rectify_u8(0, raw.images[0]);
  double err = 0, err_raw = 0;
  int n = 0;
  for (int y = 20; y < 130; ++y)
    for (int x = 20; x < 180; ++x, ++n)
      for (int c = 0; c < 3; ++c) {
        err += std::abs(out.at(x, y, c) - truth.images[0].at(x, y, c));
        err_raw += std::abs(raw.images[0].at(x, y, c) - truth.images[0].at(x, y, c));
      }
  EXPECT_LT(err / (3 * n), 4.0);  // grey levels: bilinear resampling blurs a little
  EXPECT_GT(err_raw, 3 * err);    // and the distortion mattered
}

TEST(Rectify, RemapTableInvertsTheDistortion) {
  const Rig rig = rig_with_distortion(-0.12, 0.03);
  const Rectifier rect(rig);
  EXPECT_EQ(rect.ideal_rig().cameras[1].model.k1, 0.0);
  const CameraModel& raw = rig.cameras[1].model;
  const CameraModel& ideal = rect.ideal_rig().cameras[1].model;
  for (int v = 0; v < 150; v += 13)
    for (int u = 0; u < 200; u += 17) {
      const Vec2 src = rect.source_pixel(1, u, v);
      // The raw pixel's ray is the ideal pixel's ray.
      EXPECT_LT((raw.ray(src) - ideal.ray(Vec2(u, v))).norm(), 1e-6);
    }
}

TEST(Rectify, GreyAndColourLayouts) {
  const Rig rig = rig_with_distortion(0, 0);
  const Rectifier rect(rig);
  ImageU8 img(200, 150, 3, 0);
  img.at(10, 10, 0) = 90, img.at(10, 10, 1) = 30, img.at(10, 10, 2) = 60;
  const MatchImage colour = rect.rectify(0, img, 5, true);
  EXPECT_FLOAT_EQ(colour.at(10, 10)[1], 30.0f);
  EXPECT_FLOAT_EQ(colour.at(10, 10)[3], 0.0f);
  EXPECT_FLOAT_EQ(colour.at(-5, -5)[0], 0.0f);  // border
  const MatchImage grey = rect.rectify(0, img, 5, false);
  EXPECT_EQ(grey.channels, 1);
  EXPECT_FLOAT_EQ(grey.at(10, 10)[0], 60.0f);
  EXPECT_FLOAT_EQ(grey.at(10, 10)[1], 0.0f);
}

TEST(Rectify, WrongSizeOrChannelsIsAShapeError) {
  const Rectifier rect(rig_with_distortion(0, 0));
  EXPECT_THROW((void)rect.rectify(0, ImageU8(100, 150, 3), 4, true), ShapeError);
  EXPECT_THROW((void)rect.rectify(0, ImageU8(200, 150, 2), 4, true), ShapeError);
}

}  // namespace
}  // namespace evg::mapper
