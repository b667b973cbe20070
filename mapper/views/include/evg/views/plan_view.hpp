#pragma once
// The plan view: one pixel per grid column, coloured by the topmost cell of the column's
// largest occupied cluster (a cluster is a run of consecutive opaque cells in the column).
#include "evg/core/image.hpp"
#include "evg/views/views.hpp"

namespace evg::mapper {

struct PlanViewOptions {
  Rgb8 background{0, 0, 0};      ///< a column with no opaque cell
  Rgb8 uncoloured{255, 0, 255};  ///< a cluster none of whose cells an image painted
};

/// Cluster of one column: cells [bottom, top] (inclusive); empty when top < bottom.
struct ColumnCluster {
  int bottom = 0;
  int top = -1;
};

/// The largest run of opaque cells in column (i, j); ties go to the higher run.
[[nodiscard]] ColumnCluster largest_cluster(const ColouredGrid& grid, int i, int j);

/// Image of dims.x by dims.y pixels, +y up (row 0 is the column j = dims.y - 1). A pixel is the
/// colour of its cluster's top cell, or of the highest painted cell of the cluster if the top
/// cell was never painted.
[[nodiscard]] ImageU8 render_plan_view(const ColouredGrid& grid,
                                       const PlanViewOptions& options = {});

}  // namespace evg::mapper
