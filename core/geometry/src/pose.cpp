#include "evg/core/pose.hpp"

#include <algorithm>
#include <cmath>

namespace evg {

Mat3 rotation_from_ypr(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

Pose make_pose(const Vec3& translation, double yaw, double pitch, double roll) {
  Pose T = Pose::Identity();
  T.linear() = rotation_from_ypr(yaw, pitch, roll);
  T.translation() = translation;
  return T;
}

const Mat3& R_body_optical() {
  // Columns: optical x (right) = -body y, optical y (down) = -body z, optical z = body x.
  static const Mat3 R = (Mat3() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
  return R;
}

double rotation_angle(const Mat3& R) {
  const double c = std::clamp((R.trace() - 1.0) * 0.5, -1.0, 1.0);
  return std::acos(c);
}

Pose perturb(const Pose& T, const Vec3& dt, const Vec3& drot) {
  Pose D = Pose::Identity();
  const double angle = drot.norm();
  if (angle > 0) D.linear() = Eigen::AngleAxisd(angle, drot / angle).toRotationMatrix();
  D.translation() = dt;
  return T * D;
}

}  // namespace evg
