#pragma once
// The guard on self-calibration (docs/calibration.md, "The guard"): a fitted rig replaces the
// reported one only when its corrections stay within the reported calibration's stated
// tolerance and, on views the fit did not use, it makes the three cameras agree better than
// the reported rig does. Matches alone leave weak directions (a common pitch against k1 and
// focal, a common convergence); views that see one plane at one depth, such as a corridor's
// wall seen side on, do not pin them, and a fit can then move far along them while its
// reprojection error falls. Uses images, the reported rig and the floor height only, never
// the truth.
#include <cstddef>
#include <string>
#include <vector>

#include "evg/calibrate/self_calibration.hpp"
#include "evg/core/image.hpp"
#include "evg/core/rig.hpp"
#include "evg/io/dataset.hpp"

namespace evg::mapper {

/// How far `corrected` moves `reported`'s image: the maximum, over a 41 x 31 grid of raw
/// pixels including the corners, of the distance in `reported`'s rectified (undistorted) image
/// between where each model puts the pixel's ray. The simulator's calibration residual
/// (docs/simulate.md) with the corrected camera in the truth's place, so a fit that found the
/// truth has the size of the reported calibration's error.
[[nodiscard]] double correction_size_px(const RigCamera& reported, const RigCamera& corrected);

struct RigCheckParams {
  /// A correction that moves any pixel of a camera further than this is refused [px]; 0: no
  /// limit. The reported calibration is stated to be off by up to about 2 px (docs/simulate.md);
  /// a fit that helps can land 5 to 6 px from the truth by this measure, along its weak
  /// directions (docs/calibration.md): four times the statement.
  double tolerance_px = 8.0;
  int views = 8;  ///< views not used by the fit, spread over the run, matched with both rigs
  /// A range within this of the floor height counts as on the floor [m].
  double floor_tolerance_m = 0.01;

  /// Throws evg::InputError naming the bad key.
  void validate(const std::string& where = "rig check") const;
};

/// How well the three cameras agree with a rig on some views, from the matcher alone.
struct RigAgreement {
  int views = 0;
  int features = 0;  ///< interest points ranged (with a best hypothesis)
  /// Of those, the distinctive ones: best cost below `distinct_ratio` x the best cost more
  /// than three hypotheses away.
  int distinct = 0;
  /// Of those, the ones whose best range puts them within `floor_tolerance_m` of the data
  /// set's floor height: the floor seen at the height the robot knows it is at.
  int at_floor = 0;
  /// How well the three cameras agree, the measure compared: the median of the features' best
  /// match cost (a rig whose projections miss the true matches makes them cost more; both
  /// rigs see the same images, so the costs compare) [grey levels^2].
  double median_cost = 0.0;
  [[nodiscard]] double distinct_fraction() const {
    return features > 0 ? double(distinct) / features : 0.0;
  }
  /// How well the ranges agree with the known floor height: the fraction at the floor. A rig
  /// moved along a direction the matches cannot see (a common convergence, pitch, k1) bends
  /// or lifts the floor, and this fraction falls.
  [[nodiscard]] double floor_fraction() const {
    return features > 0 ? double(at_floor) / features : 0.0;
  }
};

/// The guard's decision and what it was based on.
struct RigChoice {
  bool kept_fitted = false;
  std::string reason;                 ///< one sentence, for the log and the calibration file
  std::vector<double> correction_px;  ///< per camera, correction_size_px of the fitted rig
  double tolerance_px = 0.0;
  std::vector<std::size_t> check_views;  ///< data set view indices matched with both rigs
  bool check_on_fit_views = false;       ///< none was left over: checked on the fit's own
  RigAgreement reported, fitted;         ///< empty when there were no views to check on
};

/// Ground views with textured images that are not in `used`, `count` of them spread evenly
/// over the run and, view by view, over the headings of a stop.
[[nodiscard]] std::vector<std::size_t> check_views(const io::Dataset& dataset,
                                                   const std::vector<std::size_t>& used, int count);

/// One view to check a rig on: its raw textured images (one per rig camera) and its pose.
struct CheckShot {
  std::vector<ImageU8> raw;
  Pose T_world_rig = Pose::Identity();
};

/// Agreement of `rig`'s cameras on `shots`, matched with `params.stereo` as self-calibration
/// matches.
[[nodiscard]] RigAgreement measure_agreement(const Rig& rig, const std::vector<CheckShot>& shots,
                                             double floor_z, const SelfCalibrationParams& params,
                                             const RigCheckParams& check,
                                             const ProgressFn& progress = {});

/// Chooses between `reported` and `fitted`: the fitted rig is kept only if no camera's
/// correction exceeds the tolerance, and on `shots` (views the fit did not use) it makes the
/// cameras agree better (a lower median cost) and puts at least as many ranges at the floor
/// height. Both rigs are measured on `shots` whenever there are any. `check_views` is left
/// empty.
[[nodiscard]] RigChoice decide_rig(const Rig& reported, const Rig& fitted,
                                   const std::vector<CheckShot>& shots, double floor_z,
                                   const SelfCalibrationParams& params, const RigCheckParams& check,
                                   const ProgressFn& progress = {},
                                   const std::string& shots_are = "views the fit did not use");

/// The views self_calibrate fits with `params` (to check a rig fitted before, on the views that
/// fit left over).
[[nodiscard]] std::vector<std::size_t> self_calibration_views(const io::Dataset& dataset,
                                                              const SelfCalibrationParams& params);

/// decide_rig between the data set's reported rig and `fit`'s, on check_views() of the data set;
/// on the fit's own views where the fit used every view.
[[nodiscard]] RigChoice choose_rig(const io::Dataset& dataset, const SelfCalibration& fit,
                                   const SelfCalibrationParams& params, const RigCheckParams& check,
                                   const ProgressFn& progress = {});

}  // namespace evg::mapper
