#pragma once
// Shared by the range and likelihood scores: the data set a ranges file is judged against.
#include <string>

#include "evg/io/dataset.hpp"
#include "evg/io/ranges_io.hpp"

namespace evg::metrics::detail {

/// The data set of `dataset_dir` with the rig the ranges were made with (their features'
/// pixels are in images rectified with it), else its reported one. Throws evg::InputError for
/// a rig of another camera count.
[[nodiscard]] io::Dataset dataset_of_ranges(const io::RangesFile& ranges,
                                            const std::string& dataset_dir);

}  // namespace evg::metrics::detail
