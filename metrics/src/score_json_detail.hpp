#pragma once
// The table of scored metrics, shared by the JSON writer and the baseline comparison so the
// two can never disagree about names, kinds or which direction is better.
#include <optional>
#include <string>
#include <vector>

#include "evg/metrics/grid_score.hpp"

namespace evg::metrics::detail {

enum class MetricKind { kRatio, kDistance, kColour };

struct RatioMetric {
  const char* name;
  bool higher_is_better;
  std::optional<double> (*of)(const CellCounts&);
};

/// Every ratio in a band, in JSON order.
inline const std::vector<RatioMetric>& ratio_metrics() {
  static const std::vector<RatioMetric> all = {
      {"occupied_precision", true, occupied_precision},
      {"occupied_recall", true, occupied_recall},
      {"occupied_f1", true, occupied_f1},
      {"occupied_precision_tol1", true, occupied_precision_tol1},
      {"occupied_recall_tol1", true, occupied_recall_tol1},
      {"occupied_f1_tol1", true, occupied_f1_tol1},
      {"occupied_iou", true, occupied_iou},
      {"empty_precision", true, empty_precision},
      {"empty_recall", true, empty_recall},
      {"empty_f1", true, empty_f1},
      {"empty_iou", true, empty_iou},
      {"unknown_fraction", false, unknown_fraction},
      {"false_free_rate", false, false_free_rate},
  };
  return all;
}

}  // namespace evg::metrics::detail
