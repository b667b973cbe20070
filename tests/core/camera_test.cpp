#include "evg/core/camera.hpp"

#include <gtest/gtest.h>

#include "evg/core/error.hpp"
#include "evg/core/rig.hpp"

namespace evg {

TEST(Camera, ProjectsAndUnprojectsRoundTrip) {
  CameraModel c = CameraModel::ideal(640, 480, 1.0);
  c.k1 = -0.08;
  c.k2 = 0.01;
  for (double u : {0.0, 100.0, 319.5, 639.0})
    for (double v : {0.0, 239.5, 479.0}) {
      const Vec3 r = c.ray(Vec2(u, v));
      const auto px = c.project(r * 3.7);
      ASSERT_TRUE(px);
      EXPECT_NEAR(px->x(), u, 1e-6);
      EXPECT_NEAR(px->y(), v, 1e-6);
    }
}

TEST(Camera, PrincipalPointProjectsOnAxis) {
  const CameraModel c = CameraModel::ideal(640, 480, 1.0471975512);
  const auto px = c.project(Vec3(0, 0, 2));
  ASSERT_TRUE(px);
  EXPECT_DOUBLE_EQ(px->x(), 319.5);
  EXPECT_DOUBLE_EQ(px->y(), 239.5);
  // 60 degree field: the image edge (-0.5) sits at 30 degrees.
  EXPECT_NEAR(c.project(Vec3(-std::tan(0.5235987756), 0, 1))->x(), -0.5, 1e-9);
}

TEST(Camera, BehindCameraDoesNotProject) { EXPECT_FALSE(CameraModel().project(Vec3(0, 0, -1))); }

TEST(Camera, ValidateNamesTheBadKey) {
  CameraModel c;
  c.fx = -1;
  try {
    c.validate("cams.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "fx");
    EXPECT_NE(std::string(e.what()).find("cams.yaml"), std::string::npos);
  }
}

TEST(Rig, EquilateralCamerasAreOneBaselineApartAndLookForward) {
  EquilateralRigParams p;
  p.baseline_m = 0.1;
  const Rig rig = make_equilateral_rig(p);
  ASSERT_EQ(rig.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    EXPECT_NEAR(
        (rig.cameras[i].T_rig_camera.translation() - rig.cameras[j].T_rig_camera.translation())
            .norm(),
        0.1, 1e-12);
    // Optical axis (z) along body +x.
    EXPECT_TRUE(rig.cameras[i].T_rig_camera.linear().col(2).isApprox(Vec3::UnitX()));
  }
  Vec3 centroid = Vec3::Zero();
  for (const auto& c : rig.cameras) centroid += c.T_rig_camera.translation() / 3.0;
  EXPECT_LT(centroid.norm(), 1e-12);
  // cam2 is the top one.
  EXPECT_GT(rig.cameras[2].T_rig_camera.translation().z(), 0.0);
}

}  // namespace evg

namespace evg {
namespace {

TEST(CameraModel, RawPixelOfIdealSeesTheIdealPixelsRay) {
  CameraModel m;
  m.k1 = -0.08;
  m.k2 = 0.01;
  const CameraModel ideal = m.undistorted();
  for (const Vec2 px : {Vec2(0, 0), Vec2(319.5, 239.5), Vec2(600, 20), Vec2(33.25, 470.75)}) {
    const Vec2 raw = m.raw_pixel_of_ideal(px);
    EXPECT_LT((m.ray(raw) - ideal.ray(px)).norm(), 1e-9) << px.transpose();
  }
  EXPECT_LT((m.raw_pixel_of_ideal(Vec2(m.cx, m.cy)) - Vec2(m.cx, m.cy)).norm(), 1e-12);
  EXPECT_GT((m.raw_pixel_of_ideal(Vec2(0, 0)) - Vec2(0, 0)).norm(), 1.0);  // k1 < 0 pulls in
}

}  // namespace
}  // namespace evg
