#pragma once
// A calibration file: a rig (cameras, intrinsics, mount poses) that replaces a data set's
// reported calibration, e.g. the one `evgrid calibrate` refines from the images
// (docs/calibration.md). JSON, "format": "evgrid-calibration", "schema_version": 1.
#include <string>
#include <vector>

#include "evg/core/rig.hpp"
#include "evg/io/dataset.hpp"

namespace evg::io {

inline constexpr int kCalibrationSchemaVersion = 1;

struct CalibrationFile {
  std::string dataset;  ///< name of the data set it was made from
  std::string method;   ///< e.g. "self-calibration"
  Rig rig;
  std::vector<double> rms_per_round_px;  ///< robust reprojection RMS per round [px]
  int views = 0;                         ///< views it was estimated from
  int observations = 0;                  ///< correspondences it was estimated from
};

/// Writes atomically. Throws evg::IoError.
void write_calibration(const std::string& path, const CalibrationFile& calibration);
/// Reads and checks a calibration file; throws evg::IoError / evg::InputError naming the file
/// and key.
[[nodiscard]] CalibrationFile read_calibration(const std::string& path);

/// The data set's reported rig replaced by `calibration`'s. Throws evg::InputError naming
/// `file` if the camera count or an image size differs.
void apply_calibration(Dataset& dataset, const CalibrationFile& calibration,
                       const std::string& file);

/// The rig as JSON text, and back (the form ranges files keep the rig they were made with).
[[nodiscard]] std::string rig_to_json_text(const Rig& rig);
[[nodiscard]] Rig rig_from_json_text(const std::string& text, const std::string& file);

}  // namespace evg::io
