#pragma once
// The views that calibration learns from (private to evg::calibrate).
#include <cstddef>
#include <vector>

#include "evg/io/dataset.hpp"

namespace evg::mapper::detail {

/// `count` ground views with textured images (and plain ones too when `need_plain`), spread
/// evenly over the run; all of them if there are fewer. The middle view of each of `count`
/// even shares; with `stagger`, the k-th share's view k views into it instead, so that where
/// a stop's views are its headings in turn the picks fall on every heading. Throws
/// evg::InputError if there is none.
[[nodiscard]] std::vector<std::size_t> pick_views(const io::Dataset& dataset, int count,
                                                  bool need_plain, bool stagger = false);

}  // namespace evg::mapper::detail
