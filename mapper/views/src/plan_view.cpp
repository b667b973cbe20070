// The plan view: the colour of the topmost cell of each column's largest occupied cluster.
#include "evg/views/plan_view.hpp"

#include <tbb/parallel_for.h>

namespace evg::mapper {

ImageU8 render_plan_view(const ColouredGrid& grid, const PlanViewOptions& options) {
  const CellIndex d = grid.spec().dims;
  ImageU8 img(d.x(), d.y(), 3);
  tbb::parallel_for(0, d.y(), [&](int j) {
    for (int i = 0; i < d.x(); ++i) {
      const ColumnCluster cl = largest_cluster(grid.log_odds(), i, j, grid.opaque_above());
      Rgb8 rgb = options.background;
      if (!cl.empty()) {
        rgb = options.uncoloured;
        for (int k = cl.top; k >= cl.bottom; --k) {
          if (const auto c = grid.colour(grid.spec().linear(CellIndex(i, j, k)))) {
            rgb = *c;
            break;
          }
        }
      }
      for (int ch = 0; ch < 3; ++ch) img.at(i, d.y() - 1 - j, ch) = rgb[ch];
    }
  });
  return img;
}

}  // namespace evg::mapper
