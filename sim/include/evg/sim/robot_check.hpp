#pragma once
// The scene's robot checked along the planned traverse (docs/scenes.md `robot`,
// docs/physics.md), before anything is rendered.
#include <vector>

#include "evg/physics/bodies.hpp"
#include "evg/sim/scene.hpp"
#include "evg/sim/traverse.hpp"

namespace evg::sim {

/// The world's meshes as fixed geometry for evg::physics, names kept.
[[nodiscard]] std::vector<physics::StaticMesh> static_meshes(const World& world);

/// The robot's base (x, y, floor_z) at each traverse stop, in stop order; overhead views are
/// not stops.
[[nodiscard]] std::vector<Vec3> robot_stops(const std::vector<PlannedView>& views, double floor_z);

/// When `scene.robot` is set, throws evg::InputError (file: the scene, key "robot") naming the
/// stop (index and position) or the segment between two stops, and the mesh the robot's body
/// hits first along `views`' stops. Does nothing for a scene without a robot.
void check_robot_traverse(const Scene& scene, const std::vector<PlannedView>& views);

}  // namespace evg::sim
