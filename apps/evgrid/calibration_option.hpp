#pragma once
// The --calibration option that every command reading a data set's images shares: a rig from
// `evgrid calibrate` that replaces the data set's reported calibration.
#include <CLI/CLI.hpp>
#include <string>

#include "evg/io/calibration_io.hpp"
#include "evg/io/dataset.hpp"

namespace evg::app {

inline void add_calibration_option(CLI::App& sub, std::string& path) {
  sub.add_option("--calibration", path,
                 "rig calibration from `evgrid calibrate` (default: the data set's reported one)");
}

/// The data set, with its rig replaced by the calibration file's when one is given.
[[nodiscard]] inline io::Dataset read_dataset_calibrated(const std::string& dir,
                                                         const std::string& calibration) {
  io::Dataset dataset = io::read_dataset(dir);
  if (!calibration.empty())
    io::apply_calibration(dataset, io::read_calibration(calibration), calibration);
  return dataset;
}

}  // namespace evg::app
