#pragma once
// The simulated cameras' true imperfections, drawn per camera from the run's seed, and the
// calibration reported to the mapper: the true one with a stated residual error.
#include <cstdint>
#include <vector>

#include "evg/core/rig.hpp"
#include "evg/io/dataset.hpp"
#include "evg/sim/scene.hpp"

namespace evg::sim {

/// Throws evg::InputError (file `where`) for imperfection amounts out of their sane range.
void validate_imperfections(const ImperfectionParams& p,
                            const std::string& where = "imperfections");

/// The cameras as built: geometry in `rig`, colour response in `response` (per camera).
struct TrueCameras {
  Rig rig;
  std::vector<io::CameraImperfections> response;
};

/// Draws each camera's imperfections, every one uniform within its switch's bound:
/// k1 in [-k1_max, k1_max]; cx, cy offsets in [-offset, offset] px; mount rotation in
/// [-misalignment, misalignment] rad about each optical axis (translation exact); gamma per
/// channel in [1 - spread, 1 + spread]; noise sigma as stated; blur sigma in [0, blur_px]
/// per image axis. Switched-off imperfections leave the nominal value. Throws
/// evg::InputError (ImperfectionParams::validate()) for amounts out of range.
[[nodiscard]] TrueCameras draw_true_cameras(const Rig& nominal, const ImperfectionParams& p,
                                            std::uint64_t seed);

/// Max over a dense pixel grid of the rectification error of `reported` for a camera that is
/// really `truth` [px]: a raw pixel is rectified with the reported model to the ideal
/// (undistorted reported) camera; the error is its distance from where the pixel's true ray
/// lands in that rectified image. Mount translations are taken as equal.
[[nodiscard]] double rectification_residual_px(const RigCamera& truth, const RigCamera& reported,
                                               int samples_x = 41, int samples_y = 31);

struct ReportedCalibration {
  Rig rig;                          ///< what the data set hands the mapper
  std::vector<double> residual_px;  ///< measured max residual per camera [px]
  double max_residual_px = 0.0;     ///< max over cameras [px]
};

/// The true calibration with errors in k1, focal length, principal point and mount rotation
/// (a seeded random mix), scaled per camera so its measured max residual is a seeded value in
/// [0.75, 1] x `bound_px`. bound_px = 0 reports the truth exactly.
[[nodiscard]] ReportedCalibration report_calibration(const Rig& truth, double bound_px,
                                                     std::uint64_t seed);

}  // namespace evg::sim
