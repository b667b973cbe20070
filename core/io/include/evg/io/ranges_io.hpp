#pragma once
// The ranges file written by `evgrid stereo`: features, whole match curves and best ranges of
// any number of views, in a compact versioned binary (docs/stereo.md, "Ranges file").
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "evg/core/match_curve.hpp"
#include "evg/core/rig.hpp"

namespace evg::io {

inline constexpr std::uint32_t kRangesFormatVersion = 2;  ///< 1 is still read

struct RangesFile {
  std::string dataset;        ///< the data set the ranges came from (informational)
  std::vector<int> cameras;   ///< rig cameras the matcher used (baselines for scoring)
  double max_range_m = 12.0;  ///< ranges are stored as 16-bit fractions of this [m]
  /// The calibration the features were rectified and ranged with (version 2; empty when read
  /// from version 1, whose ranges used the data set's reported rig).
  std::optional<Rig> rig;
  std::vector<ViewRanges> views;
};

/// Writes atomically. Ranges are quantised to max_range_m / 65535 and costs to bfloat16
/// (8 significant bits); pixels, rays and best indices are exact. Throws evg::IoError.
void write_ranges(const std::string& path, const RangesFile& ranges);

/// Reads a ranges file. Throws evg::IoError naming the path on a bad magic, an unknown
/// version, truncation or inconsistent counts.
[[nodiscard]] RangesFile read_ranges(const std::string& path);
/// The same reader on a ranges file's bytes in a seekable stream (an open file, or memory for
/// the fuzzers); `name` is what errors name. read_ranges() opens the file and calls this.
[[nodiscard]] RangesFile read_ranges_from(std::istream& in, const std::string& name);

/// Takes the views with the given ids out of `file`, in that order. Throws evg::InputError
/// naming `path` and `key` for an id the file holds no ranges of.
[[nodiscard]] std::vector<ViewRanges> take_views(RangesFile& file,
                                                 const std::vector<std::string>& ids,
                                                 const std::string& path, const std::string& key);

/// The stored value a range becomes (what read_ranges() will return for it).
[[nodiscard]] float quantise_range(float range_m, double max_range_m);
/// The stored value a cost becomes (bfloat16, round to nearest even).
[[nodiscard]] float quantise_cost(float cost);

}  // namespace evg::io
