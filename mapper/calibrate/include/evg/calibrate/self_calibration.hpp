#pragma once
// Self-calibration of the stereo rig from the run's own textured images (docs/calibration.md).
// The reported calibration is off by up to about two pixels; trinocular matches over-determine
// the relative geometry of the cameras, so a small bundle adjustment over every camera's
// orientation, focal length and radial distortion (the feature points in the rig frame as
// nuisance unknowns) brings it much closer. Uses images and the reported rig only, never the
// truth.
#include <vector>

#include "evg/core/match_curve.hpp"
#include "evg/core/progress.hpp"
#include "evg/core/rig.hpp"
#include "evg/io/dataset.hpp"
#include "evg/stereo/matcher.hpp"
#include "evg/stereo/stereo_params.hpp"

namespace evg::mapper {

/// A correction of one camera, in units that move a pixel at the image corner by about one
/// pixel each (so one prior width suits them all).
struct CameraCorrection {
  Vec3 rotation_px = Vec3::Zero();  ///< rotation vector x focal length [px]
  double focal_px = 0.0;            ///< focal change x corner radius (normalised) [px]
  double k1_px = 0.0;               ///< k1 change x focal x corner radius^3 [px]
};

/// `camera` with `c` applied (rotation about the optical centre, focal, k1).
[[nodiscard]] RigCamera apply_correction(const RigCamera& camera, const CameraCorrection& c);

/// One feature seen by two or more cameras: where each camera's raw (distorted) image shows it.
struct RigCorrespondence {
  std::vector<int> cameras;      ///< rig indices
  std::vector<Vec2> raw_pixels;  ///< per camera, raw image pixel [px]
  Vec3 p_rig{0, 0, 1};           ///< starting estimate of the point, rig frame [m]
  /// A known height: the point should satisfy floor_normal_rig . p_rig + floor_offset_m = 0
  /// (it lies on the data set's floor, whose height the robot knows).
  bool on_floor = false;
  Vec3 floor_normal_rig{0, 0, 1};  ///< world up in the rig frame
  double floor_offset_m = 0.0;     ///< rig origin's height above the floor [m]
};

struct SelfCalibrationParams {
  int views = 16;  ///< views used, spread evenly over the run
  /// Spread them over the headings of the stops too (docs/calibration.md, "The guard": the
  /// default's views are all side on where a stop has 4 headings). Off by default until the
  /// suite is rerun with it.
  bool spread_headings = false;
  int features_per_view = 1500;    ///< most distinctive matches kept per view
  int rounds = 3;                  ///< match -> refine -> match again with the refined rig
  int search_radius_px = 3;        ///< 2-D search around the best range's projection [px]
  double distinct_ratio = 0.6;     ///< best cost below this x the best cost elsewhere [1]
  double cost_quantile = 0.5;      ///< only matches at most the view's cost at this quantile [1]
  double huber_px = 1.0;           ///< residuals beyond this are down-weighted [px]
  double prior_px = 4.0;           ///< prior width of each correction unit [px]
  double floor_band_m = 0.05;      ///< matches this close to the floor height are floor points [m]
  double floor_band_min_m = 0.01;  ///< each round narrows the band 3x, down to this [m]
  double floor_sigma_m = 0.005;    ///< how well a floor point's height is known [m]; 0: unused
  int iterations = 20;             ///< Levenberg-Marquardt iterations per round
  /// The matcher that finds the features; a few thousand are plenty to choose 1500 from.
  StereoParams stereo = [] {
    StereoParams p;
    p.max_features = 3000;
    return p;
  }();

  /// Throws evg::InputError naming the bad key.
  void validate(const std::string& where = "self-calibration") const;
};

/// Bundle adjustment result over the correspondences.
struct RigRefinement {
  Rig rig;                                    ///< the refined rig
  std::vector<CameraCorrection> corrections;  ///< per rig camera, relative to the input rig
  double rms_before_px = 0.0;                 ///< robust RMS reprojection error, start [px]
  double rms_after_px = 0.0;                  ///< after refinement [px]
  int observations = 0;                       ///< correspondences used
  int inliers = 0;                            ///< of which end within 3 huber widths
  int floor_points = 0;                       ///< correspondences of known height
};

/// Refines every camera of `rig` so the correspondences agree. Correspondences alone leave a
/// common rotation, a common focal change and a common convergence (an offset in inverse
/// depth) unobservable; floor points of known height pin all but the common yaw, which stays
/// that of `rig` (as do the others when there are no floor points). Throws evg::InputError if there
/// are too few correspondences.
[[nodiscard]] RigRefinement refine_rig(const Rig& rig, const std::vector<RigCorrespondence>& obs,
                                       const SelfCalibrationParams& params);

/// The distinctive features of one matched view, re-found in every other camera by a 2-D
/// sub-pixel search around the projection of their best range, in raw pixels of `rig`.
[[nodiscard]] std::vector<RigCorrespondence> find_correspondences(
    const Rig& rig, const MatchView& view, const MatchSetup& setup,
    const std::vector<RangedFeature>& features, const Pose& T_world_rig, double floor_z,
    const SelfCalibrationParams& params);

struct SelfCalibration {
  RigRefinement refinement;  ///< of the last round, relative to the reported rig
  int views = 0;
  std::vector<std::size_t> view_indices;  ///< the data set views the fit used
  std::vector<double> rms_per_round_px;   ///< robust RMS, reported rig, then after each round
};

/// Matches `params.views` views of the data set, refines its reported rig, and repeats.
[[nodiscard]] SelfCalibration self_calibrate(const io::Dataset& dataset,
                                             const SelfCalibrationParams& params,
                                             const ProgressFn& progress = {});

}  // namespace evg::mapper
