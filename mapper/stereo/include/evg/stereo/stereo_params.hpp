#pragma once
// Parameters of the trinocular stereo front end (docs/stereo.md). Defaults follow the Moravec
// report.
#include <string>
#include <vector>

namespace evg::mapper {

struct StereoParams {
  // Interest operator.
  int max_features = 10000;    ///< features per view, over all cameras
  int variance_radius_px = 1;  ///< colour variance over a (2r+1)^2 box [px]
  int nms_radius_px = 1;       ///< a feature is the maximum of its (2r+1)^2 box [px]; 3x3
                               ///< maxima of 3x3 variance fill 10,000 (5x5 of 5x5: ~4,900)
  double min_variance = 2.0;   ///< bland pixels below this are never features [grey levels^2]
  int spread_cell_px = 0;      ///< > 0: take maxima round-robin over cells of this size, strongest
                               ///< first in each, so features spread over the view [px];
                               ///< 0: the strongest over the whole view
  // Match window and cost.
  double window_area_px = 65.0;  ///< match window area [px]
  bool round_window = true;      ///< false: a square window of about the same area (ablation)
  bool colour = true;            ///< false: match the grey image only (ablation)
  double mean_clip = 20.0;       ///< clip of the patch-mean difference [grey levels]; 0: plain SSD
  int fine_radius_px = 2;        ///< fine search radius around the nominal track [px]; 0: none
  double fine_penalty = 10.0;    ///< cost per px^2 of fine-search offset [grey levels^2]
  // Range hypotheses along the interest camera's ray.
  double step_px = 1.0;       ///< hypothesis step in the fastest-moving other camera [px]
  double voxel_m = 0.02;      ///< smallest step, reached at very short range [m]
  double min_range_m = 0.3;   ///< nearest hypothesis [m]
  double max_range_m = 12.0;  ///< farthest hypothesis [m]
  std::vector<int> cameras;   ///< rig cameras to use (two or more); empty: all

  /// Throws evg::InputError naming the bad key (`where` names the source, e.g. a file).
  void validate(const std::string& where = "stereo") const;
};

}  // namespace evg::mapper
