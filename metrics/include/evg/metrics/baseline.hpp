#pragma once
// Regression check: a GridScore against a stored `evgrid score --json` output, metric by
// metric, within tolerances (docs/metrics.md, "Baselines").
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "evg/metrics/grid_score.hpp"

namespace evg::metrics {

/// Absolute tolerances: a change no larger than these is "same".
struct Tolerances {
  double ratio = 0.005;       ///< precision, recall, F1, IoU, fractions, rates [fraction]
  double distance_m = 0.002;  ///< accuracy_m / completeness_m mean, median, p95 [m]
  double colour = 0.5;        ///< colour errors [grey levels of 255]
  /// Per metric, by name ("occupied_f1", "accuracy_m", "accuracy_m.p95", "colour.rms").
  std::map<std::string, double> per_metric;

  void validate() const;  ///< throws InputError on a negative value or an unknown name
  /// Sets "ratio", "distance", "colour" or a per-metric tolerance from KEY=VALUE text.
  void set_from_text(const std::string& key_equals_value);
};

enum class Change { kSame, kBetter, kWorse };

struct MetricComparison {
  std::string band;    ///< "all", "mouse", ... or "" for grid-wide metrics (colour)
  std::string metric;  ///< e.g. "occupied_f1", "accuracy_m.p95", "colour.rms"
  std::optional<double> baseline, current;  ///< nullopt: undefined (or missing)
  double tolerance = 0;
  Change change = Change::kSame;
  std::string note;  ///< why, when not a plain numeric change ("now undefined", "missing")
};

struct BaselineComparison {
  std::vector<MetricComparison> metrics;  ///< every compared metric
  std::vector<std::string> warnings;      ///< e.g. the baseline used another truth
  [[nodiscard]] std::vector<MetricComparison> with(Change change) const;
  [[nodiscard]] bool regressed() const { return !with(Change::kWorse).empty(); }
};

/// Compares `current` with the score JSON at baseline_path. A metric is worse when it moved
/// the wrong way by more than its tolerance, or became undefined, or is missing from
/// `current`. Throws IoError / InputError (naming the file and key) for a bad baseline.
[[nodiscard]] BaselineComparison compare_to_baseline(const GridScore& current,
                                                     const std::string& baseline_path,
                                                     const Tolerances& tolerances);

}  // namespace evg::metrics
