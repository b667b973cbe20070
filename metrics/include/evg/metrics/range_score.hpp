#pragma once
// Scoring stereo ranges against the simulator's truth (docs/stereo.md, "Scoring"). A range is
// correct when its z-depth error is within what `tolerance_px` of disparity means at the true
// depth: dz = tolerance_px * z^2 / (f b), f the interest camera's focal length [px] and b the
// baseline to the farthest other camera the matcher used.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "evg/core/progress.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/ranges_io.hpp"

namespace evg::metrics {

struct RangeScoreParams {
  double tolerance_px = 1.0;                        ///< disparity tolerance [px]
  std::vector<double> percentiles{50, 90, 95, 99};  ///< of the errors, in percent
  void validate() const;
};

struct RangeCounts {
  std::size_t features = 0;  ///< features whose pixel saw a surface in the truth
  std::size_t correct = 0;
  std::size_t unranged = 0;                  ///< features without a best range (counted as wrong)
  std::vector<double> error_m_percentiles;   ///< |z error| [m], per RangeScoreParams percentile
  std::vector<double> error_px_percentiles;  ///< |error| in pixels of disparity
  [[nodiscard]] double correct_fraction() const {
    return features ? double(correct) / double(features) : 0.0;
  }
};

struct RangeScore {
  RangeScoreParams params;
  std::size_t views = 0;
  std::size_t no_truth = 0;  ///< features whose pixel saw nothing (left out)
  /// Features whose true surface lies outside the hypotheses the matcher searched (nearer than
  /// its first or beyond its last, by more than the tolerance): no range on that curve could be
  /// correct (left out of the fractions; counted here, and in correct_fraction_with_outside()).
  std::size_t outside_search = 0;
  RangeCounts overall;
  std::map<std::string, RangeCounts> by_material;       ///< by the truth's material name
  std::map<std::string, RangeCounts> by_camera;         ///< "cam0", ...
  std::vector<std::pair<std::string, double>> by_view;  ///< view id, correct fraction
  /// The overall fraction with the outside-search features counted as wrong.
  [[nodiscard]] double correct_fraction_with_outside() const {
    const double n = double(overall.features + outside_search);
    return n > 0 ? double(overall.correct) / n : 0.0;
  }
};

/// One feature's verdict, for tests and pictures.
struct RangeVerdict {
  bool has_truth = false;
  bool outside_search = false;  ///< the true depth is outside the searched hypotheses
  double z_m = 0, z_true_m = 0, tolerance_m = 0;
  int material = 255;
  [[nodiscard]] bool correct() const {
    return has_truth && std::abs(z_m - z_true_m) <= tolerance_m;
  }
};

/// Scores every view of `ranges` against the truth of `dataset_dir` (reads truth/ and the
/// reported calibration). Throws evg::InputError for a view id the data set lacks.
[[nodiscard]] RangeScore score_ranges(const io::RangesFile& ranges, const std::string& dataset_dir,
                                      const RangeScoreParams& params,
                                      const ProgressFn& progress = {});

[[nodiscard]] std::string range_score_to_json(const RangeScore& score);
/// Writes range_score_to_json() atomically. Throws evg::IoError.
void write_range_score_json(const std::string& path, const RangeScore& score);
/// A short table for the terminal.
[[nodiscard]] std::string format_range_score(const RangeScore& score);

}  // namespace evg::metrics
