#pragma once
// Trajectory text files: one pose per line, as the common trajectory-evaluation tools read
// them (docs/scenes.md `traverse.poses_file`, docs/training-data.md `poses/`).
#include <string>
#include <vector>

#include "evg/core/pose.hpp"

namespace evg::io {

/// One TUM line, "timestamp tx ty tz qx qy qz qw\n" (unit quaternion, w >= 0).
[[nodiscard]] std::string tum_line(double timestamp, const Pose& T);

/// The poses of a trajectory file, in file order. Each line holds either 8 numbers, the TUM
/// format `timestamp tx ty tz qx qy qz qw`, or 7, `x y z qw qx qy qz`; one file uses one of
/// the two. Blank lines and lines starting with '#' are skipped. A quaternion must be unit
/// to 1%. Throws evg::IoError if the file cannot be read and evg::InputError naming the file
/// and line for anything else (a wrong column count, a word, a non-finite number, no poses).
[[nodiscard]] std::vector<Pose> read_trajectory(const std::string& path);

}  // namespace evg::io
