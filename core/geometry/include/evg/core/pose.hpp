#pragma once
// Poses and frames. See docs/conventions.md: world is z-up, metres, radians; a pose named
// T_a_b maps points from frame b into frame a (p_a = T_a_b * p_b).
#include <Eigen/Geometry>

namespace evg {

inline constexpr double kPi = 3.14159265358979323846;

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;

/// Body (robot, rig) frame: x forward, y left, z up. Yaw about +z, pitch about +y, roll about +x
/// applied as R = Rz(yaw) * Ry(pitch) * Rx(roll). [rad]
Mat3 rotation_from_ypr(double yaw, double pitch, double roll);

/// Pose from a translation [m] and yaw/pitch/roll [rad].
Pose make_pose(const Vec3& translation, double yaw, double pitch = 0.0, double roll = 0.0);

/// Rotation from the camera optical frame (x right, y down, z forward) to the body frame.
const Mat3& R_body_optical();

/// Rotation angle of a rotation matrix [rad], in [0, pi].
double rotation_angle(const Mat3& R);

/// Small pose perturbation: translation [m] plus rotation vector [rad], composed on the right.
Pose perturb(const Pose& T, const Vec3& dt, const Vec3& drot);

}  // namespace evg
