#pragma once
// A calibrated multi-camera rig: each camera's model and its pose in the rig (body) frame.
#include <string>
#include <vector>

#include "evg/core/camera.hpp"

namespace evg {

struct RigCamera {
  std::string name;  ///< e.g. "cam0"
  CameraModel model;
  Pose T_rig_camera = Pose::Identity();  ///< optical frame -> rig body frame
};

struct Rig {
  std::vector<RigCamera> cameras;
  std::size_t size() const { return cameras.size(); }
  /// Camera i's pose in the world for a rig pose.
  Pose T_world_camera(const Pose& T_world_rig, std::size_t i) const {
    return T_world_rig * cameras.at(i).T_rig_camera;
  }
};

/// Parameters of the Moravec report's trinocular head: three parallel cameras at the corners of an
/// equilateral triangle in the rig's y-z plane (two below, one above), all looking along +x.
struct EquilateralRigParams {
  double baseline_m = 0.12;        ///< side of the triangle [m]
  int width = 640;                 ///< [px]
  int height = 480;                ///< [px]
  double hfov_rad = 1.0471975512;  ///< horizontal field of view [rad] (60 degrees)
  double pitch_rad = 0.0;          ///< common downward tilt (positive looks down) [rad]
  void validate() const;
};

/// cam0 lower left, cam1 lower right, cam2 top centre; the rig origin is the triangle centroid.
Rig make_equilateral_rig(const EquilateralRigParams& p);

}  // namespace evg
