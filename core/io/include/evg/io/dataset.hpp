#pragma once
// The data set on disk: the contract between sim and mapper (docs/dataset.md).
// read_dataset() gives what a robot would have: images, reported poses, reported calibration.
// read_truth() gives what only the simulator knows; the mapper never calls it.
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/rig.hpp"

namespace evg::io {

/// Written: 3 (training views). Read: 1 to 3 (docs/dataset.md, "Versions").
inline constexpr int kDatasetSchemaVersion = 3;
inline constexpr int kOldestDatasetSchemaVersion = 1;

/// kGround: a stop's rig view, used for mapping. kOverhead: a fixed-mount triplet, for
/// learning only. kTraining: the Moravec report's fourth "training" camera, mounted high on the
/// robot and looking down and forward, one view per stop, for learning only.
enum class ViewKind { kGround, kOverhead, kTraining };
const char* to_string(ViewKind k);

struct ViewRecord {
  std::string id;  ///< "v000", unique
  ViewKind kind = ViewKind::kGround;
  int stop = -1;             ///< traverse stop, -1 for overhead views
  double heading_rad = 0.0;  ///< nominal compass heading (yaw) [rad]
  /// Reported pose (with pose noise, if any). A training view's is its stop's first heading's:
  /// the training camera rides the rig, T_world_camera = T_world_rig * training_rig's mount.
  Pose T_world_rig = Pose::Identity();
  std::vector<std::string> textured;  ///< per camera, relative path; empty if not rendered
  std::vector<std::string> plain;     ///< per camera, relative path
};

struct Dataset {
  std::string root;  ///< directory the data set was read from (not stored)
  int schema_version = kDatasetSchemaVersion;
  std::string name;
  std::uint64_t seed = 0;
  GridSpec grid;         ///< the map volume the data set was made for
  double floor_z = 0.0;  ///< floor height in the world [m] (height bands start here)
  Rig rig;               ///< calibration as reported (with residual error)
  Rig training_rig;      ///< the training camera (one), as calibrated; empty: none
  std::vector<ViewRecord> views;
  /// Per rig camera, its colour response relative to the reference camera, which the mapper's
  /// image readers correct (set from a calibration file, docs/calibration.md; not stored in
  /// dataset.json). Empty: images are used as they are.
  std::vector<Vec3> colour_gamma;

  std::string path(const std::string& relative) const { return root + "/" + relative; }
  /// The cameras that took a view's images: the training camera for a training view.
  const Rig& rig_of(const ViewRecord& v) const {
    return v.kind == ViewKind::kTraining ? training_rig : rig;
  }
};

/// Per-camera imperfections the simulator applied (truth only).
struct CameraImperfections {
  Vec3 gamma{1, 1, 1};       ///< colour response c' = 1 - (1 - c)^gamma, per channel
  double noise_sigma = 0.0;  ///< sensor noise [grey levels of 255]
  double blur_x_px = 0.0;    ///< Gaussian blur sigma, horizontal [px]
  double blur_y_px = 0.0;    ///< vertical [px]
};

struct PoseNoise {
  double jitter_m = 0.0;            ///< per-view translation noise, sigma [m]
  double jitter_rad = 0.0;          ///< per-view rotation noise, sigma [rad]
  double drift_m_per_stop = 0.0;    ///< random-walk translation step, sigma [m]
  double drift_rad_per_stop = 0.0;  ///< random-walk heading step, sigma [rad]
  double stop_m = 0.0;              ///< per-stop translation error shared by its views, sigma [m]
  double stop_rad = 0.0;            ///< per-stop rotation error shared by its views, sigma [rad]
  bool any() const {
    return jitter_m > 0 || jitter_rad > 0 || drift_m_per_stop > 0 || drift_rad_per_stop > 0 ||
           stop_m > 0 || stop_rad > 0;
  }
};

struct TruthView {
  std::string id;
  Pose T_world_rig = Pose::Identity();  ///< true pose
  std::vector<std::string> depth;       ///< per camera: OpenEXR, z-depth along the optical axis [m]
  std::vector<std::string> material;    ///< per camera: 8-bit PNG of material ids, 255 = none
  /// Per camera: 16-bit PNG of instance ids (instance_names index + 1), 0 = none. Empty in a
  /// schema 1 data set, which has no instance images.
  std::vector<std::string> instance;
};

struct DatasetTruth {
  Rig rig;                                   ///< the true calibration
  Rig training_rig;                          ///< the training camera's (exactly as reported)
  std::vector<CameraImperfections> cameras;  ///< per rig camera
  double calibration_residual_px = 0.0;      ///< stated max residual of the reported calibration
  PoseNoise pose_noise;
  std::vector<std::string> material_names;  ///< id -> name
  std::vector<std::string> instance_names;  ///< instance id - 1 -> scene object name
  std::vector<TruthView> views;             ///< same order as Dataset::views
  std::string occupancy;                    ///< uint8 grid of TruthFlags (relative path)
  std::string albedo;                       ///< SparseColours of occupied cells (relative path)
};

/// Reads DIR/dataset.json. Throws evg::IoError / evg::InputError naming the file and key.
Dataset read_dataset(const std::string& dir);
/// The same reader on the text of DIR/dataset.json in a seekable stream (an open file, or
/// memory for the fuzzers); errors name DIR/dataset.json. read_dataset() opens and calls this.
Dataset read_dataset_from(std::istream& dataset_json, const std::string& dir);
/// Reads DIR/truth/truth.json.
DatasetTruth read_truth(const std::string& dir);

/// Writes DIR/dataset.json atomically.
void write_dataset(const std::string& dir, const Dataset& dataset);
/// Writes DIR/truth/truth.json atomically (DIR/truth must exist).
void write_truth(const std::string& dir, const DatasetTruth& truth);

}  // namespace evg::io
