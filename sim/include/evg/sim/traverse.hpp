#pragma once
// The run's view plan: the Moravec report's traverse (stops x compass headings) plus overhead
// triplets.
#include <string>
#include <vector>

#include "evg/io/dataset.hpp"
#include "evg/sim/scene.hpp"

namespace evg::sim {

/// One view of the run with its true rig pose.
struct PlannedView {
  std::string id;  ///< "v000", "v001", ... in plan order
  io::ViewKind kind = io::ViewKind::kGround;
  int stop = -1;                        ///< traverse stop; -1 for overhead views
  double heading_rad = 0.0;             ///< compass heading (yaw) [rad]
  Pose T_world_rig = Pose::Identity();  ///< true pose
};

/// View id of plan index i: "v" and at least three digits.
[[nodiscard]] std::string view_id(std::size_t index);

/// Stop-major ground views (stop s, heading h is view s * headings + h), the rig
/// `rig_height_m` above `floor_z`, headings evenly spaced starting at the direction of travel;
/// then one overhead view per pose in `T_world_rig_overhead`. Throws evg::InputError
/// (TraverseParams::validate()) for a traverse that cannot be run.
[[nodiscard]] std::vector<PlannedView> plan_views(const TraverseParams& traverse, double floor_z,
                                                  const std::vector<Pose>& T_world_rig_overhead);

/// Appends one training view per stop (after every other view, so the others keep their ids):
/// the pose of the stop's first ground view, which the training camera rides on.
void add_training_views(std::vector<PlannedView>& views);

}  // namespace evg::sim
