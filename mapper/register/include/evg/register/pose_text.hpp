#pragma once
// A pose given on the command line: "x,y,z,roll,pitch,yaw" (metres, degrees) or a file whose
// one non-comment line is "x y z qw qx qy qz" (metres, unit quaternion).
#include <string>

#include "evg/core/pose.hpp"

namespace evg::mapper {

/// Parses `value` as six comma-separated numbers, or else reads it as a pose file. Throws
/// evg::InputError naming `key` (and the file and line) for a bad value or an unparsable file.
[[nodiscard]] Pose parse_pose_argument(const std::string& value, const std::string& key);

/// Reads a pose file: one line "x y z qw qx qy qz"; '#' starts a comment. The quaternion must
/// have a norm within 1e-3 of 1 (it is then normalised).
[[nodiscard]] Pose read_pose_file(const std::string& path, const std::string& key = "pose");

/// Roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll) (docs/conventions.md) [rad].
[[nodiscard]] Vec3 roll_pitch_yaw(const Mat3& R);

}  // namespace evg::mapper
