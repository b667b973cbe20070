// The reference colour kernel: each sampled pixel's ray walked cell by cell to the first opaque
// cell. Slow and plain; the tests hold the z-buffer kernel to it.
#include "colour_detail.hpp"
#include "evg/colour/colour.hpp"
#include "evg/core/grid_walk.hpp"

namespace evg::mapper {

CellColours project_colours_reference(const DenseGrid<float>& log_odds,
                                      const std::vector<ColourSource>& sources,
                                      const ColourOptions& options) {
  options.validate();
  detail::check_sources(sources);
  CellColours out;
  out.spec = log_odds.spec();
  out.cells = exposed_opaque_cells(log_odds, options.opaque_above, &out.opaque_cells);
  detail::paint_all(sources, options,
                    [&](std::size_t s, std::vector<std::int32_t>& winners) {
                      const ColourSource& src = sources[s];
                      const detail::PixelSamples samples(src.camera, options.pixel_stride);
                      const Vec3 origin = src.T_world_camera.translation();
                      for (std::size_t n = 0; n < samples.size(); ++n) {
                        const Vec3 dir = src.T_world_camera.linear() *
                                         src.camera.ray(Vec2(samples.u(n), samples.v(n)));
                        const std::int64_t hit =
                            first_cell_above(log_odds, origin, dir, options.near_m,
                                             options.max_range_m, options.opaque_above);
                        if (hit >= 0) winners[n] = std::int32_t(out.find(std::uint32_t(hit)));
                      }
                    },
                    out, {});
  return out;
}

}  // namespace evg::mapper
