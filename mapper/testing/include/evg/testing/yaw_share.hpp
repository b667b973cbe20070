#pragma once
// The share of a yaw error that a motion prior keeps when it pins every other direction: the
// known answer of the rotation-trust tests (docs/registration.md, "Rotations trusted at the
// samples' radius"), for point to plane and for the probability residuals alike.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "evg/core/pose.hpp"

namespace evg::test {

struct Spread {
  Vec3 centroid = Vec3::Zero();
  double radius = 0;  ///< RMS distance of the points from their centroid [m]
};

inline Spread centroid_and_rms_radius(const std::vector<Vec3>& points) {
  Spread s;
  for (const Vec3& p : points) s.centroid += p;
  s.centroid /= double(points.size());
  double radius_sq = 0;
  for (const Vec3& p : points) radius_sq += (p - s.centroid).squaredNorm();
  s.radius = std::sqrt(radius_sq / double(points.size()));
  return s;
}

/// The yaw of `T` against `truth` (signed about +z) as a share of `turn` [1].
inline double yaw_left(const Pose& T, const Pose& truth, double turn) {
  const Eigen::AngleAxisd left(T.linear() * truth.linear().transpose());
  return left.angle() * (left.axis().z() < 0 ? -1 : 1) / turn;
}

/// prior / (prior + samples) in yaw, the samples' yaw information (`information`, 6 x 6 over
/// translation and rotation, at the solution) scaled as the trust scales it: their best-fixed
/// rotation trusted to `sigma_m` at `radius` (`at_radius`), or their best-fixed translation to
/// `sigma_m`; the prior allows `sigma_yaw` [rad].
inline double expected_yaw_kept(const Eigen::Matrix<double, 6, 6>& information, double sigma_m,
                                double sigma_yaw, double radius, bool at_radius) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> t(information.topLeftCorner<3, 3>());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> w(information.bottomRightCorner<3, 3>());
  const double alpha = at_radius ? radius * radius / (sigma_m * sigma_m * w.eigenvalues()[2])
                                 : 1 / (sigma_m * sigma_m * t.eigenvalues()[2]);
  const double prior = 1 / (sigma_yaw * sigma_yaw), data = alpha * information(5, 5);
  return prior / (prior + data);
}

}  // namespace evg::test
