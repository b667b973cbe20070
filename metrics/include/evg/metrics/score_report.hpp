#pragma once
// Plain-text tables of scores and baseline comparisons, for the command line to print.
#include <string>

#include "evg/metrics/baseline.hpp"
#include "evg/metrics/grid_score.hpp"

namespace evg::metrics {

/// The ratio table, the counts behind it and the colour line. "-" marks an undefined value.
[[nodiscard]] std::string format_score_table(const GridScore& score);

/// What got worse (with by how much), what improved, and the warnings.
[[nodiscard]] std::string format_baseline_report(const BaselineComparison& comparison,
                                                 const std::string& baseline_path);

}  // namespace evg::metrics
