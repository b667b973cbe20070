// The fast colour kernel: each sampled pixel's ray cast through the grid's opaque bricks
// (OpaqueBricks), skipping the empty space in front of the first opaque cell 8 cells at a
// time. The camera rays are computed once per camera model, not once per image.
#include <tbb/parallel_for.h>

#include <array>

#include "colour_detail.hpp"
#include "evg/colour/colour.hpp"
#include "evg/colour/colour_bricks.hpp"
#include "evg/core/error.hpp"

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

ImagePrediction predict_images(const DenseGrid<float>& log_odds, const CellColours& colours,
                               const std::vector<ColourSource>& sources,
                               const ColourOptions& options) {
  options.validate();
  detail::check_sources(sources);
  if (!(colours.spec == log_odds.spec()))
    throw ShapeError("predict_images: the colours belong to another grid");
  const OpaqueBricks bricks(log_odds, options.opaque_above);
  const detail::CellSlots slots(colours.spec, colours.cells);
  const CameraRays camera_rays(sources, options.pixel_stride);
  struct PerImage {
    double error = 0;  // sum over predicted pixels [grey^2]
    double cost = 0;   // sum over all pixels: error, or the distance from the image's mean
    std::size_t pixels = 0, predicted = 0;
  };
  std::vector<PerImage> per_image(sources.size());
  tbb::parallel_for(std::size_t(0), sources.size(), [&](std::size_t s) {
    const ColourSource& src = sources[s];
    const Pose& T = src.T_world_camera;
    const std::vector<Vec3>& rays = camera_rays.rays[camera_rays.model_of[s]];
    const detail::PixelSamples samples(src.camera, options.pixel_stride);
    PerImage& out = per_image[s];
    out.pixels = rays.size();
    const auto pixel = [&](std::size_t n, int c) {
      return double(src.image.at(samples.u(n), samples.v(n), src.image.channels == 3 ? c : 0));
    };
    std::array<double, 3> mean{0, 0, 0};
    for (std::size_t n = 0; n < rays.size(); ++n)
      for (int c = 0; c < 3; ++c) mean[c] += pixel(n, c) / double(rays.size());
    const auto distance2 = [&](std::size_t n, const std::array<double, 3>& to) {
      double e = 0;
      for (int c = 0; c < 3; ++c) e += (pixel(n, c) - to[c]) * (pixel(n, c) - to[c]);
      return e / 3.0;
    };
    for (std::size_t n = 0; n < rays.size(); ++n) {
      const std::int64_t hit = bricks.first_opaque(T.translation(), T.linear() * rays[n],
                                                   options.near_m, options.max_range_m);
      const std::int32_t slot = hit < 0 ? -1 : slots(std::uint32_t(hit));
      if (slot < 0 || colours.stats[std::size_t(slot)].count == 0) {
        out.cost += distance2(n, mean);
        continue;
      }
      const CellColourStats& cell = colours.stats[std::size_t(slot)];
      const double e =
          distance2(n, {255.0 * cell.mean[0], 255.0 * cell.mean[1], 255.0 * cell.mean[2]});
      out.error += e;
      out.cost += e;
      ++out.predicted;
    }
  });
  ImagePrediction p;  // summed in image order: the same bytes for any thread count
  double error = 0, cost = 0;
  for (const PerImage& i : per_image) {
    error += i.error;
    cost += i.cost;
    p.pixels += i.pixels;
    p.predicted += i.predicted;
  }
  p.mean_error_grey2 = p.predicted ? error / double(p.predicted) : 0.0;
  p.mean_cost_grey2 = p.pixels ? cost / double(p.pixels) : 0.0;
  return p;
}

}  // namespace evg::mapper
