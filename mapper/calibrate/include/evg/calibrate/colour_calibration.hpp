#pragma once
// Colour calibration from the run's own plain images, as the Moravec report does it
// (docs/calibration.md, "Colour"): wall points that every camera sees are found by ranging the
// view's textured images; where the plain images are smooth around such a point in every
// camera (sharp edges excised), the patch means of the reference camera and of each other
// camera are a sample of their colour relation, per channel. A one-parameter least-squares
// gamma curve c' = 1 - (1 - c)^gamma through those samples is the camera's correction.
// Uses images and the rig only, never the truth.
#include <array>
#include <string>
#include <vector>

#include "evg/core/image.hpp"
#include "evg/core/match_curve.hpp"
#include "evg/core/progress.hpp"
#include "evg/core/rig.hpp"
#include "evg/io/calibration_io.hpp"
#include "evg/io/dataset.hpp"
#include "evg/stereo/stereo_params.hpp"

namespace evg::mapper {

/// One wall point's intensity in one channel, in [0, 1]: the reference camera's and another's.
struct ColourPair {
  float reference = 0;
  float other = 0;
};

/// Per rig camera, per channel (RGB): the pairs against the reference camera (empty for it).
using ColourSamples = std::vector<std::array<std::vector<ColourPair>, 3>>;

struct ColourCalibrationParams {
  int views = 16;                   ///< ground views used, spread evenly over the run
  int reference_camera = 0;         ///< the camera the others are corrected to
  int patch_radius_px = 2;          ///< a sample is the mean of a (2r+1)^2 patch [px]
  int edge_margin_px = 2;           ///< the smoothness test looks this much wider [px]
  double max_patch_std_grey = 3.0;  ///< rougher patches (in any camera) hold an edge: excised
  double saturation_grey = 3.0;     ///< samples this close to 0 or 255 are clipped: dropped
  double outlier_sigmas = 4.0;      ///< residuals beyond this many robust sigmas are dropped
  int min_samples = 100;            ///< fewer pairs in a channel: left uncorrected (gamma 1)
  /// The matcher that finds the wall points; features on every kind of surface suffice.
  StereoParams stereo = [] {
    StereoParams p;
    p.max_features = 3000;
    return p;
  }();

  /// Throws evg::InputError naming the bad key.
  void validate(const std::string& where = "colour calibration") const;
};

/// The least-squares gamma through `pairs`: the g in [kMinColourGamma, kMaxColourGamma] that
/// minimises sum (other - (1 - (1 - reference)^g))^2. 1 for no pairs.
[[nodiscard]] double fit_gamma(const std::vector<ColourPair>& pairs);

/// Adds the samples of one view to `samples` (sized to the rig): each ranged feature's point is
/// projected into every camera's raw plain image, and where all patches are smooth and
/// unclipped, their means pair the reference camera with each other camera.
void add_colour_samples(const Rig& rig, const std::vector<ImageU8>& plain,
                        const std::vector<RangedFeature>& features, const Pose& T_world_rig,
                        const ColourCalibrationParams& params, ColourSamples& samples);

/// Fits every camera's gamma per channel against the reference camera, with outliers (points
/// a camera sees differently, e.g. occluded) trimmed over three rounds. `kept`, when given,
/// receives the pairs that the final fits used.
[[nodiscard]] io::ColourCalibration fit_colour_gammas(const ColourSamples& samples,
                                                      const ColourCalibrationParams& params,
                                                      ColourSamples* kept = nullptr);

struct ColourFit {
  io::ColourCalibration calibration;
  ColourSamples samples;  ///< the pairs the fits used
};

/// Ranges `params.views` ground views with `rig` (their textured images), samples their plain
/// images and fits the gammas. Throws evg::InputError for bad parameters or a data set without
/// ground views that have textured and plain images.
[[nodiscard]] ColourFit calibrate_colour(const io::Dataset& dataset, const Rig& rig,
                                         const ColourCalibrationParams& params,
                                         const ProgressFn& progress = {});

}  // namespace evg::mapper
