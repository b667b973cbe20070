#pragma once
// The JSON form of a GridScore (docs/metrics.md): what `evgrid score --json` writes and what
// `--baseline` reads back. Undefined ratios and distances are JSON null.
#include <string>

#include "evg/metrics/grid_score.hpp"

namespace evg::metrics {

inline constexpr const char* kScoreFormat = "evgrid-score";
inline constexpr int kScoreSchemaVersion = 1;

[[nodiscard]] std::string score_to_json(const GridScore& score);
/// Writes score_to_json() to path atomically. Throws IoError.
void write_score_json(const std::string& path, const GridScore& score);

}  // namespace evg::metrics
