#pragma once
// A grid shape in words, for ShapeError messages.
#include <sstream>
#include <string>

#include "evg/core/grid.hpp"

namespace evg::metrics::detail {

inline std::string describe(const GridSpec& s) {
  std::ostringstream o;
  o << s.dims.x() << "x" << s.dims.y() << "x" << s.dims.z() << " cells of " << s.cell_size
    << " m at (" << s.origin.x() << ", " << s.origin.y() << ", " << s.origin.z() << ")";
  return o.str();
}

}  // namespace evg::metrics::detail
