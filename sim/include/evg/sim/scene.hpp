#pragma once
// A scene file (docs/scenes.md) parsed into the world plus everything a run needs.
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/rig.hpp"
#include "evg/physics/robot_path.hpp"
#include "evg/sim/world.hpp"

namespace evg::sim {

/// The run's path (docs/scenes.md `traverse`): the Moravec report's straight line of stops, a
/// polyline of waypoints with stops spaced along it, or an explicit list of rig poses.
struct TraverseParams {
  enum class Kind {
    kLine,       ///< `stops` stops `spacing_m` apart from `start` along `direction_rad`
    kWaypoints,  ///< stops `spacing_m` apart (arc length) along the polyline `waypoints`
    kPoses,      ///< one stop per pose of `poses` (read from `poses_file`)
  };
  /// Where the first compass heading at a stop points.
  enum class Facing {
    kFixed,  ///< `direction_rad` at every stop
    kPath,   ///< along the path: the direction of the segment the stop lies on
  };
  Kind kind = Kind::kLine;
  Vec3 start{0.3, 1.0, 0.0};   ///< first stop, world [m] (z ignored: rig height below)
  double direction_rad = 0.0;  ///< direction of travel (yaw) [rad]
  int stops = 25;              ///< number of stops (waypoints, poses: counted by the parser)
  double spacing_m = 0.4;      ///< between stops [m]
  int headings = 4;            ///< compass headings per stop, evenly spaced from the first
  double rig_height_m = 0.5;   ///< rig centre above the floor (knee height) [m]
  Facing facing = Facing::kFixed;
  std::vector<Vec2> waypoints;  ///< kWaypoints: the polyline in the floor plane, world [m]
  std::vector<Pose> poses;      ///< kPoses: T_world_rig of each stop's first heading
  std::string poses_file;       ///< kPoses: the file they came from
  void validate() const;        ///< throws evg::InputError (file "traverse")
};

/// T_world_rig of each stop's first heading, in path order (the first `traverse.stops`).
/// Throws evg::InputError (TraverseParams::validate()) for a traverse that cannot be run.
[[nodiscard]] std::vector<Pose> traverse_stops(const TraverseParams& traverse, double floor_z);

/// Stops `spacing_m` apart (arc length) along a polyline, the first at its start, as many as
/// fit; each with the yaw of the segment it lies on [rad] (a stop on a vertex takes the
/// outgoing segment's).
struct PathStop {
  Vec2 position;
  double yaw_rad = 0.0;
};
[[nodiscard]] std::vector<PathStop> stops_along(const std::vector<Vec2>& waypoints,
                                                double spacing_m);

/// Imperfections of the simulated cameras; each switchable, all drawn from the run's seed.
struct ImperfectionParams {
  bool distortion = true;
  double k1_max = 0.08;  ///< |k1| drawn up to this
  bool principal_offset = true;
  double principal_offset_px = 4.0;  ///< max offset of cx, cy [px]
  bool misalignment = true;
  double misalignment_rad = 0.004;  ///< max mount rotation per axis [rad]
  bool gamma = true;
  double gamma_spread = 0.25;  ///< gamma drawn in [1 - spread, 1 + spread] per channel
  bool noise = true;
  double noise_sigma = 1.5;  ///< sensor noise [grey levels]
  bool blur = true;
  double blur_px = 0.6;                  ///< max blur sigma, drawn per axis [px]
  double calibration_residual_px = 2.0;  ///< max error of the reported calibration [px]
  void disable_all();
  void validate() const;  ///< throws evg::InputError (file "imperfections")
};

/// The Moravec report's fourth "training" camera: one camera mounted high on the robot,
/// looking down and forward, that images every stop for learning (never for mapping).
struct TrainingCameraParams {
  Vec3 position{0.0, 0.0, 0.9};     ///< mount in the rig body frame (x forward, z up) [m]
  double yaw_rad = 0.0;             ///< mount heading relative to the rig [rad]
  double pitch_rad = 0.5235987756;  ///< downward tilt (positive looks down) [rad] (30 degrees)
  int width = 640;                  ///< [px]
  int height = 480;                 ///< [px]
  double hfov_rad = 1.5707963268;   ///< horizontal field of view [rad] (90 degrees)
  void validate() const;            ///< throws evg::InputError (file "training_camera")
  /// The camera, named "train": ideal pinhole (no distortion), optical frame on the mount.
  [[nodiscard]] RigCamera camera() const;
};

struct Scene {
  std::string name;
  std::string path;  ///< file it came from
  World world;
  GridSpec grid;
  double floor_z = 0.0;
  EquilateralRigParams rig;
  ProjectorParams projector;
  TraverseParams traverse;
  std::vector<Pose> overhead;  ///< T_world_rig of each overhead (training) triplet
  /// When present, one training view per stop (evg::sim::add_training_views).
  std::optional<TrainingCameraParams> training_camera;
  ImperfectionParams imperfections;
  /// The robot that carries the rig; when present, simulate refuses a traverse along which
  /// its body hits the world (evg/sim/robot_check.hpp).
  std::optional<physics::RobotBody> robot;
};

/// Parses a scene file (format: docs/scenes.md). Unknown keys, missing files and bad values
/// throw evg::InputError naming the file, line and key; an unreadable scene file throws
/// evg::IoError.
[[nodiscard]] Scene load_scene(const std::string& path);
/// The same parser on a scene file's text in a stream (an open file, or memory for the
/// fuzzers). `path` is what errors name, and the files the scene names (meshes, textures,
/// poses) resolve against its folder. load_scene() opens the file and calls this.
[[nodiscard]] Scene load_scene_from(std::istream& in, const std::string& path);

/// The small configuration tests use: fewer stops and headings, small images, coarse grid.
void make_quick(Scene& scene);

}  // namespace evg::sim
