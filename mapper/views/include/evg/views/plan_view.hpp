#pragma once
// The plan view: one pixel per grid column, coloured by the topmost cell of the column's
// largest occupied cluster (evg::largest_cluster of the opaque cells; the export's plan view
// picks its cell by the same rule and colours it by height).
#include "evg/core/image.hpp"
#include "evg/views/views.hpp"

namespace evg::mapper {

struct PlanViewOptions {
  Rgb8 background = kNoCellColour;     ///< a column with no opaque cell
  Rgb8 uncoloured = kUnpaintedColour;  ///< a cluster none of whose cells an image painted
};

/// Image of dims.x by dims.y pixels, +y up (row 0 is the column j = dims.y - 1). A pixel is the
/// colour of its cluster's top cell, or of the highest painted cell of the cluster if the top
/// cell was never painted.
[[nodiscard]] ImageU8 render_plan_view(const ColouredGrid& grid,
                                       const PlanViewOptions& options = {});

}  // namespace evg::mapper
