// Cylindrical panoramas, ray-cast through the grid's opaque bricks (the reference walks cell by
// cell with evg::walk_segment), and runthroughs.
#include "evg/views/panorama.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>

#include "evg/colour/colour_bricks.hpp"
#include "evg/core/error.hpp"
#include "evg/core/grid_walk.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/image_io.hpp"
#include "panorama_reference.hpp"

namespace evg::mapper {
namespace {

/// Colour of the first opaque cell along the ray, cell by cell (the reference).
Rgb8 cast(const ColouredGrid& grid, const Vec3& from, const Vec3& dir, const PanoramaOptions& o) {
  const std::int64_t hit =
      first_cell_above(grid.log_odds(), from, dir, 0.0, o.max_range_m, grid.opaque_above());
  return hit < 0 ? o.background : grid.colour(std::size_t(hit)).value_or(o.uncoloured);
}

/// The panorama's pixel rays, each coloured by `cast(p_world, dir)`.
template <class Cast>
ImageU8 render(const Standpoint& at, const PanoramaOptions& o, const Cast& cast_ray) {
  o.validate();
  ImageU8 img(o.width, o.height, 3);
  const double top = std::tan(o.vfov_rad / 2);
  tbb::parallel_for(0, o.height, [&](int r) {
    const double h = top * (1.0 - 2.0 * (r + 0.5) / o.height);
    for (int c = 0; c < o.width; ++c) {
      const double azimuth = at.yaw_rad + o.hfov_rad / 2 - (c + 0.5) * o.hfov_rad / o.width;
      const Vec3 dir = Vec3(std::cos(azimuth), std::sin(azimuth), h).normalized();
      const Rgb8 rgb = cast_ray(at.p_world, dir);
      for (int ch = 0; ch < 3; ++ch) img.at(c, r, ch) = rgb[ch];
    }
  });
  return img;
}

ImageU8 render_with(const ColouredGrid& grid, const OpaqueBricks& bricks, const Standpoint& at,
                    const PanoramaOptions& o) {
  return render(at, o, [&](const Vec3& from, const Vec3& dir) {
    const std::int64_t hit = bricks.first_opaque(from, dir, 0.0, o.max_range_m);
    return hit < 0 ? o.background : grid.colour(std::size_t(hit)).value_or(o.uncoloured);
  });
}

}  // namespace

void PanoramaOptions::validate() const {
  if (width < 1 || width > 20000) throw InputError("", 0, "width", "must be in [1, 20000] px");
  if (height < 1 || height > 20000) throw InputError("", 0, "height", "must be in [1, 20000] px");
  if (!(hfov_rad > 0 && hfov_rad <= 2 * 3.14159265358979))
    throw InputError("", 0, "hfov", "must be in (0, 360] degrees");
  if (!(vfov_rad > 0 && vfov_rad < 3.1))
    throw InputError("", 0, "vfov", "must be in (0, 178) degrees");
  if (!(max_range_m > 0)) throw InputError("", 0, "max_range_m", "must be positive");
}

ImageU8 render_panorama(const ColouredGrid& grid, const Standpoint& at, const PanoramaOptions& o) {
  o.validate();
  return render_with(grid, OpaqueBricks(grid.log_odds(), grid.opaque_above()), at, o);
}

ImageU8 render_panorama_reference(const ColouredGrid& grid, const Standpoint& at,
                                  const PanoramaOptions& o) {
  return render(at, o, [&](const Vec3& from, const Vec3& dir) { return cast(grid, from, dir, o); });
}

RunthroughResult write_runthrough(const ColouredGrid& grid,
                                  const std::vector<Standpoint>& standpoints,
                                  const PanoramaOptions& options, const std::string& dir,
                                  double frames_per_second, const ProgressFn& progress) {
  options.validate();
  if (standpoints.empty()) throw InputError("", 0, "standpoints", "a runthrough needs a frame");
  io::StagingDir staging(dir);
  std::vector<ImageU8> frames;
  RunthroughResult result;
  const OpaqueBricks bricks(grid.log_odds(), grid.opaque_above());  // once for all frames
  for (std::size_t i = 0; i < standpoints.size(); ++i) {
    frames.push_back(render_with(grid, bricks, standpoints[i], options));
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03zu.png", i);
    io::write_png(staging.path() + "/" + name, frames.back());
    result.frames.push_back(dir + "/" + name);
    if (progress) progress("runthrough", i + 1, standpoints.size());
  }
  io::write_gif(staging.path() + "/runthrough.gif", frames, frames_per_second);
  result.gif = dir + "/runthrough.gif";
  staging.commit();
  return result;
}

}  // namespace evg::mapper
