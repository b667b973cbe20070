// The fast colour kernel: each sampled pixel's ray cast through the grid's opaque bricks
// (OpaqueBricks), skipping the empty space in front of the first opaque cell 8 cells at a
// time. The camera rays are computed once per camera model, not once per image.
#include <tbb/parallel_for.h>

#include "colour_detail.hpp"
#include "evg/colour/colour.hpp"
#include "evg/colour/colour_bricks.hpp"

namespace evg::mapper {
namespace {

bool same_camera(const CameraModel& a, const CameraModel& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.k1 == b.k1 && a.k2 == b.k2;
}

/// Unit ray directions (optical frame) of the sampled pixels of each distinct camera model.
struct CameraRays {
  std::vector<CameraModel> models;
  std::vector<std::vector<Vec3>> rays;  ///< per model, PixelSamples order
  std::vector<std::size_t> model_of;    ///< per source

  CameraRays(const std::vector<ColourSource>& sources, int stride) {
    for (const ColourSource& s : sources) {
      std::size_t m = 0;
      while (m < models.size() && !same_camera(models[m], s.camera)) ++m;
      if (m == models.size()) models.push_back(s.camera);
      model_of.push_back(m);
    }
    rays.resize(models.size());
    tbb::parallel_for(std::size_t(0), models.size(), [&](std::size_t m) {
      const detail::PixelSamples samples(models[m], stride);
      rays[m].resize(samples.size());
      for (std::size_t n = 0; n < samples.size(); ++n)
        rays[m][n] = models[m].ray(Vec2(samples.u(n), samples.v(n)));
    });
  }
};

}  // namespace

CellColours project_colours(const DenseGrid<float>& log_odds,
                            const std::vector<ColourSource>& sources, const ColourOptions& options,
                            const ProgressFn& progress) {
  options.validate();
  detail::check_sources(sources);
  CellColours out;
  out.spec = log_odds.spec();
  out.cells = exposed_opaque_cells(log_odds, options.opaque_above, &out.opaque_cells);
  const OpaqueBricks bricks(log_odds, options.opaque_above);
  const detail::CellSlots slots(out.spec, out.cells);
  const CameraRays camera_rays(sources, options.pixel_stride);
  detail::paint_all(
      sources, options,
      [&](std::size_t s, std::vector<std::int32_t>& winners) {
        const Pose& T = sources[s].T_world_camera;
        const Vec3 origin = T.translation();
        const std::vector<Vec3>& rays = camera_rays.rays[camera_rays.model_of[s]];
        for (std::size_t n = 0; n < rays.size(); ++n) {
          const std::int64_t hit = bricks.first_opaque(origin, T.linear() * rays[n], options.near_m,
                                                       options.max_range_m);
          if (hit >= 0) winners[n] = slots(std::uint32_t(hit));
        }
      },
      out, progress);
  return out;
}

}  // namespace evg::mapper
