// Validation of the run parameters a scene carries, and the quick configuration for tests.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "evg/core/error.hpp"
#include "evg/sim/scene.hpp"

namespace evg::sim {
namespace {

void require(bool ok, const char* file, const char* key, const char* message) {
  if (!ok) throw InputError(file, 0, key, message);
}

}  // namespace

void ProjectorParams::validate() const {
  require(hfov_rad > 0.05 && hfov_rad < 3.0, "projector", "hfov", "must be in (3, 170) degrees");
  require(vfov_rad > 0.05 && vfov_rad < 3.0, "projector", "vfov", "must be in (3, 170) degrees");
  require(intensity >= 0.0, "projector", "intensity", "must be zero or positive");
  require(pattern_px >= 16 && pattern_px <= 16384, "projector", "pattern_px",
          "must be in [16, 16384]");
  require(blob_px > 0.0 && blob_px < pattern_px, "projector", "blob_px",
          "must be positive and below pattern_px");
}

void TraverseParams::validate() const {
  // The path's own shape first: a bad one is why no stop fits.
  if (kind == Kind::kWaypoints) {
    require(waypoints.size() >= 2, "traverse", "waypoints", "needs at least two points");
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      require(waypoints[i].allFinite(), "traverse", "waypoints", "must be finite");
      if (i > 0 && (waypoints[i] - waypoints[i - 1]).norm() < 1e-6)
        throw InputError(
            "traverse", 0, "waypoints",
            "points " + std::to_string(i - 1) + " and " + std::to_string(i) + " coincide");
    }
    require(spacing_m > 0.0, "traverse", "spacing_m", "must be positive along waypoints");
  }
  require(stops >= 1 && stops <= 100000, "traverse", "stops", "must be in [1, 100000]");
  require(spacing_m >= 0.0, "traverse", "spacing_m", "must be zero or positive");
  require(headings >= 1 && headings <= 360, "traverse", "headings", "must be in [1, 360]");
  require(rig_height_m > 0.0, "traverse", "rig_height_m", "must be positive");
  require(std::isfinite(direction_rad), "traverse", "direction", "must be finite");
  if (kind == Kind::kWaypoints) {
    const std::size_t fit = stops_along(waypoints, spacing_m).size();
    if (std::size_t(stops) > fit)
      throw InputError("traverse", 0, "stops",
                       "the waypoints hold only " + std::to_string(fit) + " stops " +
                           (std::ostringstream() << spacing_m).str() + " m apart, not " +
                           std::to_string(stops));
  }
  if (kind == Kind::kPoses) {
    if (poses.size() < std::size_t(stops))
      throw InputError("traverse", 0, "stops",
                       "the poses file holds only " + std::to_string(poses.size()) + " poses");
    for (const Pose& T : poses)
      require(T.matrix().allFinite(), "traverse", "poses_file", "poses must be finite");
  }
}

void ImperfectionParams::disable_all() {
  distortion = false;
  principal_offset = false;
  misalignment = false;
  gamma = false;
  noise = false;
  blur = false;
  calibration_residual_px = 0.0;
}

void ImperfectionParams::validate() const {
  const char* f = "imperfections";
  require(k1_max >= 0.0 && k1_max < 0.5, f, "k1_max", "must be in [0, 0.5)");
  require(principal_offset_px >= 0.0 && principal_offset_px < 100.0, f, "principal_offset_px",
          "must be in [0, 100) px");
  require(misalignment_rad >= 0.0 && misalignment_rad < 0.1, f, "misalignment",
          "must be in [0, 5.7) degrees");
  require(gamma_spread >= 0.0 && gamma_spread < 0.9, f, "gamma_spread", "must be in [0, 0.9)");
  require(noise_sigma >= 0.0 && noise_sigma < 64.0, f, "noise_sigma",
          "must be in [0, 64) grey levels");
  require(blur_px >= 0.0 && blur_px < 10.0, f, "blur_px", "must be in [0, 10) px");
  require(calibration_residual_px >= 0.0 && calibration_residual_px < 20.0, f,
          "calibration_residual_px", "must be in [0, 20) px");
}

void TrainingCameraParams::validate() const {
  if (!(position.allFinite() && position.norm() < 5))
    throw InputError("training_camera", 0, "position", "must lie within 5 m of the rig");
  if (!(std::abs(pitch_rad) <= kPi / 2))
    throw InputError("training_camera", 0, "pitch", "must be in [-90, 90] degrees");
  if (!(hfov_rad > 0.05 && hfov_rad < 3.0))
    throw InputError("training_camera", 0, "hfov", "must be in (3, 170) degrees");
  CameraModel::ideal(width, height, hfov_rad).validate("training_camera");
}

RigCamera TrainingCameraParams::camera() const {
  validate();
  RigCamera c;
  c.name = "train";
  c.model = CameraModel::ideal(width, height, hfov_rad);
  c.T_rig_camera = make_pose(position, yaw_rad, pitch_rad, 0.0);
  c.T_rig_camera.linear() = c.T_rig_camera.linear() * R_body_optical();
  return c;
}

void make_quick(Scene& scene) {
  if (scene.training_camera) {
    scene.training_camera->width = 160;
    scene.training_camera->height = 120;
  }
  const int full_width = scene.rig.width;
  scene.rig.width = 160;
  scene.rig.height = 120;
  // Keep the projector's mottle the same size in pixels as in the full-size images.
  scene.projector.pattern_px =
      std::max(16, int(std::lround(double(scene.projector.pattern_px) * 160 / full_width)));
  scene.traverse.stops = std::min(scene.traverse.stops, 4);
  scene.traverse.headings = std::min(scene.traverse.headings, 2);
  // Same extent, 8 cm cells: 128 x 128 x 32 for the default 512 x 512 x 128 of 2 cm.
  const double factor = 0.08 / scene.grid.cell_size;
  scene.grid.cell_size = 0.08;
  for (int a = 0; a < 3; ++a)
    scene.grid.dims[a] = std::max(1, int(std::ceil(scene.grid.dims[a] / factor - 1e-9)));
}

}  // namespace evg::sim
