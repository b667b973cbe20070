#pragma once
// The Two Thresholds' options of the commands that classify a grid's cells (export, view).
#include <CLI/CLI.hpp>

#include "evg/core/grid.hpp"

namespace evg::app {

inline void add_threshold_options(CLI::App& sub, Thresholds& t) {
  sub.add_option("--occupied-threshold", t.occupied, "log-odds above this: occupied")
      ->default_val(kOccupiedAbove);
  sub.add_option("--empty-threshold", t.empty, "log-odds below this: empty")
      ->default_val(kEmptyBelow);
}

}  // namespace evg::app
