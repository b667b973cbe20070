#pragma once
// A calibration file: a rig (cameras, intrinsics, mount poses) that replaces a data set's
// reported calibration, e.g. the one `evgrid calibrate` refines from the images
// (docs/calibration.md), and each camera's colour response relative to the reference camera.
// JSON, "format": "evgrid-calibration", "schema_version": 2 (1: without the colour, still read).
#include <array>
#include <istream>
#include <string>
#include <vector>

#include "evg/core/rig.hpp"
#include "evg/io/dataset.hpp"

namespace evg::io {

inline constexpr int kCalibrationSchemaVersion = 2;

/// The colour gammas of a calibration (docs/calibration.md, "Colour"): camera i shows
/// 1 - (1 - c)^gamma[i][channel] where the reference camera shows c.
struct ColourCalibration {
  int reference_camera = 0;
  int views = 0;                            ///< views the samples came from
  std::vector<Vec3> gamma;                  ///< per rig camera, RGB; the reference's is 1
  std::vector<std::array<int, 3>> samples;  ///< per camera and channel: samples fitted
  std::vector<Vec3> rms_grey;               ///< per camera and channel: fit residual [grey]
  [[nodiscard]] bool empty() const { return gamma.empty(); }
};

/// Which rig `evgrid calibrate` kept, the fitted or the reported one, and why
/// (docs/calibration.md, "The guard"). Empty in files written before the guard.
struct RigChoiceRecord {
  std::string kept;                   ///< "fitted" or "reported"; empty: not recorded
  std::string reason;                 ///< one sentence
  double tolerance_px = 0.0;          ///< corrections beyond it are refused; 0: no limit
  std::vector<double> correction_px;  ///< per camera, how far the fit moves its image [px]
  [[nodiscard]] bool empty() const { return kept.empty(); }
};

struct CalibrationFile {
  std::string dataset;  ///< name of the data set it was made from
  std::string method;   ///< e.g. "self-calibration"
  Rig rig;
  std::vector<double> rms_per_round_px;  ///< robust reprojection RMS per round [px]
  int views = 0;                         ///< views it was estimated from
  int observations = 0;                  ///< correspondences it was estimated from
  ColourCalibration colour;              ///< empty in files of schema 1: no colour correction
  RigChoiceRecord rig_choice;            ///< optional key `rig_choice`
};

/// Writes atomically. Throws evg::IoError.
void write_calibration(const std::string& path, const CalibrationFile& calibration);
/// Reads and checks a calibration file; throws evg::IoError / evg::InputError naming the file
/// and key.
[[nodiscard]] CalibrationFile read_calibration(const std::string& path);
/// The same reader on a calibration file's text in a seekable stream (an open file, or memory
/// for the fuzzers); `name` is what errors name. read_calibration() opens and calls this.
[[nodiscard]] CalibrationFile read_calibration_from(std::istream& in, const std::string& name);

/// The data set's reported rig replaced by `calibration`'s, and its images colour-corrected by
/// the calibration's gammas when it has them and `colour` is true. Throws evg::InputError naming
/// `file` if the camera count or an image size differs.
void apply_calibration(Dataset& dataset, const CalibrationFile& calibration,
                       const std::string& file, bool colour = true);

/// The rig as JSON text, and back (the form ranges files keep the rig they were made with).
[[nodiscard]] std::string rig_to_json_text(const Rig& rig);
[[nodiscard]] Rig rig_from_json_text(const std::string& text, const std::string& file);

}  // namespace evg::io
