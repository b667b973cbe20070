#pragma once
// The pose-noise spec, e.g. "jitter=0.01m,0.5deg,drift=0.002m,0.1deg": the noise `evgrid
// simulate --pose-noise` injects and the noise `evgrid map --register --odometry-noise`
// expects, in one syntax (docs/simulate.md, "Pose noise").
#include <string>

#include "evg/io/dataset.hpp"

namespace evg::io {

/// Parses a spec such as "jitter=0.01m,0.5deg,drift=0.002m,0.1deg" (also "none", or only some
/// terms, e.g. "drift=0.2deg"). Lengths take m, cm or mm; angles deg or rad. Throws
/// evg::InputError (file `where`, key = the offending term) naming the bad value.
[[nodiscard]] PoseNoise parse_pose_noise(const std::string& spec,
                                         const std::string& where = "--pose-noise");

/// The spec parse_pose_noise() reads back to the same amounts, e.g. "jitter=0.01m,0.5deg".
[[nodiscard]] std::string format_pose_noise(const PoseNoise& noise);

/// Throws evg::InputError for a negative, non-finite or implausibly large amount.
void validate_pose_noise(const PoseNoise& noise, const std::string& where = "--pose-noise");

}  // namespace evg::io
