#pragma once
// The --calibration option that every command reading a data set's images shares: a rig from
// `evgrid calibrate` that replaces the data set's reported calibration, and whose colour gammas
// (when it has them) correct the images unless --no-colour-correction is given.
#include <CLI/CLI.hpp>
#include <string>

#include "evg/io/calibration_io.hpp"
#include "evg/io/dataset.hpp"

namespace evg::app {

inline void add_calibration_option(CLI::App& sub, std::string& path) {
  sub.add_option("--calibration", path,
                 "rig calibration from `evgrid calibrate` (default: the data set's reported one)");
}

/// --calibration and --no-colour-correction, for the commands that read images.
inline void add_calibration_option(CLI::App& sub, std::string& path, bool& no_colour_correction) {
  add_calibration_option(sub, path);
  sub.add_flag("--no-colour-correction", no_colour_correction,
               "use the images as they are, not colour-corrected by the calibration's gammas");
}

/// The data set, with its rig replaced by the calibration file's when one is given, and its
/// images colour-corrected by the file's gammas when it has them and `colour` is true.
[[nodiscard]] inline io::Dataset read_dataset_calibrated(const std::string& dir,
                                                         const std::string& calibration,
                                                         bool colour = true) {
  io::Dataset dataset = io::read_dataset(dir);
  if (!calibration.empty())
    io::apply_calibration(dataset, io::read_calibration(calibration), calibration, colour);
  return dataset;
}

}  // namespace evg::app
