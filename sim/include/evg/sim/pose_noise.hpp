#pragma once
// Injected pose noise: the reported rig poses jitter (per view) and drift (a random walk along
// the traverse) away from the true ones, by seeded, stated amounts (docs/simulate.md).
#include <cstdint>
#include <string>
#include <vector>

#include "evg/io/dataset.hpp"
#include "evg/sim/traverse.hpp"

namespace evg::sim {

/// Reported T_world_rig per view (same order as `views`).
/// Drift: a planar random walk started at zero at the first stop; before each later stop the
/// x and y errors take a N(0, drift_m_per_stop) step each and the yaw error a
/// N(0, drift_rad_per_stop) step; all headings of one stop share it. The position error is
/// added in the world frame and the yaw error turns the rig about its own vertical axis.
/// Jitter: per view, translation N(0, jitter_m) and rotation vector N(0, jitter_rad) on each
/// rig axis, composed on the right (evg::perturb). Overhead views are fixed mounts: exact.
[[nodiscard]] std::vector<Pose> reported_poses(const std::vector<PlannedView>& views,
                                               const io::PoseNoise& noise, std::uint64_t seed);

}  // namespace evg::sim
