#include <gtest/gtest.h>

#include <cmath>

#include "evg/core/pose.hpp"

namespace evg {

TEST(Pose, YawTurnsForwardTowardsLeft) {
  const Pose T = make_pose(Vec3(1, 2, 3), M_PI / 2);
  EXPECT_TRUE((T * Vec3(1, 0, 0)).isApprox(Vec3(1, 3, 3)));
}

TEST(Pose, PositivePitchLooksDown) {
  const Mat3 R = rotation_from_ypr(0, 0.3, 0);
  EXPECT_LT((R * Vec3::UnitX()).z(), 0.0);
}

TEST(Pose, OpticalFrameMapsToBody) {
  const Mat3& R = R_body_optical();
  EXPECT_TRUE((R * Vec3::UnitZ()).isApprox(Vec3::UnitX()));   // forward
  EXPECT_TRUE((R * Vec3::UnitX()).isApprox(-Vec3::UnitY()));  // right
  EXPECT_TRUE((R * Vec3::UnitY()).isApprox(-Vec3::UnitZ()));  // down
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(Pose, RotationAngleOfPerturbation) {
  const Pose T = perturb(Pose::Identity(), Vec3(0.01, 0, 0), Vec3(0, 0, 0.05));
  EXPECT_NEAR(rotation_angle(T.linear()), 0.05, 1e-12);
  EXPECT_NEAR(T.translation().x(), 0.01, 1e-12);
}

}  // namespace evg
