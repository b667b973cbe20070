#pragma once
// The robot's body checked against the world along a path of stops (docs/physics.md).
#include <optional>
#include <string>
#include <vector>

#include "evg/physics/bodies.hpp"

namespace evg::physics {

/// The robot as an upright cylinder from floor + clearance_m up to height_m above the floor, so
/// that the floor itself is not an obstacle.
struct RobotBody {
  double radius_m = 0.25;
  double height_m = 0.8;
  double clearance_m = 0.02;
  /// Throws evg::InputError (file "robot", key = the field).
  void validate() const;
};

/// Where a path first collides. to_stop = -1: at the stop itself; else on the segment
/// stop -> to_stop.
struct PathHit {
  int stop = -1;
  int to_stop = -1;
  std::string object;         ///< name of the StaticMesh hit
  Vec3 point_world{0, 0, 0};  ///< a contact point on it [m]
  double depth_m = 0.0;       ///< how far the robot's body reaches into it there [m]
};

/// stops: robot base positions (x, y, floor z). Checks each stop and the sweep between
/// consecutive stops (the cylinder placed every step_m along the segment, which leaves at
/// most step_m^2 / (8 radius_m) of the swept volume unchecked at its sides). Returns the first
/// hit in path order (stop 0, segment 0 -> 1, stop 1, ...), nullopt for a clear path. Touching
/// is not a hit, reaching in by more than 0.1 mm is. Throws evg::InputError for a bad robot,
/// mesh, stop or step.
[[nodiscard]] std::optional<PathHit> first_path_collision(const std::vector<StaticMesh>& world,
                                                          const RobotBody& robot,
                                                          const std::vector<Vec3>& stops,
                                                          double step_m = 0.02);

}  // namespace evg::physics
