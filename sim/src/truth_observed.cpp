// The observed mask. Near the camera a pixel's ray shares its cells with thousands of others,
// so rays are thinned by a min-depth pyramid: a block of 2^L x 2^L pixels is represented by
// its centre pixel's ray while the lattice of such rays is finer than `ray_spacing_cells`
// (z-depth below Z_L) and no pixel of the block has hit anything yet (below the block's
// minimum depth); past that its four children continue, down to every pixel's own ray.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>

#include "evg/core/error.hpp"
#include "evg/core/grid_walk.hpp"
#include "evg/sim/truth.hpp"
#include "truth_detail.hpp"

namespace evg::sim {
namespace {

// Normalised undistorted image coordinates (x/z, y/z) of every pixel centre.
struct RayTable {
  int width = 0, height = 0;
  std::vector<Eigen::Vector2f> xy;
  double pitch = 0;  ///< largest step between neighbouring pixels [normalised units]
};

bool same_model(const CameraModel& a, const CameraModel& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.k1 == b.k1 && a.k2 == b.k2;
}

std::shared_ptr<const RayTable> build_table(const CameraModel& model) {
  auto table = std::make_shared<RayTable>();
  table->width = model.width;
  table->height = model.height;
  table->xy.resize(std::size_t(model.width) * model.height);
  tbb::parallel_for(0, model.height, [&](int v) {
    for (int u = 0; u < model.width; ++u) {
      const Vec3 r = model.ray(Vec2(u, v));
      table->xy[std::size_t(v) * model.width + u] = Eigen::Vector2f(r.x() / r.z(), r.y() / r.z());
    }
  });
  double pitch = 0;
  for (int v = 0; v < model.height; ++v)
    for (int u = 0; u < model.width; ++u) {
      const auto& p = table->xy[std::size_t(v) * model.width + u];
      if (u + 1 < model.width)
        pitch = std::max(pitch, double((table->xy[v * model.width + u + 1] - p).norm()));
      if (v + 1 < model.height)
        pitch = std::max(pitch, double((table->xy[(v + 1) * model.width + u] - p).norm()));
    }
  table->pitch = pitch;
  return table;
}

// The 600 images of a run come from a handful of cameras: keep their tables.
std::shared_ptr<const RayTable> ray_table(const CameraModel& model) {
  static std::mutex mutex;
  static std::vector<std::pair<CameraModel, std::shared_ptr<const RayTable>>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& entry : cache)
    if (same_model(entry.first, model)) return entry.second;
  if (cache.size() >= 8) cache.erase(cache.begin());
  cache.emplace_back(model, build_table(model));
  return cache.back().second;
}

inline void mark(std::uint8_t* cell) {
  // Most visits find the bit set already; the atomic read-modify-write only when it is not.
  if (!(__atomic_load_n(cell, __ATOMIC_RELAXED) & kTruthObserved))
    __atomic_fetch_or(cell, std::uint8_t(kTruthObserved), __ATOMIC_RELAXED);
}

struct Observer {
  DenseGrid<std::uint8_t>& flags;
  const RayTable& rays;
  Mat3 R_world_camera;
  Vec3 t_world_camera;
  std::vector<float> end_z;  ///< per pixel: z-depth where its ray stops [m]
  std::vector<char> hit;     ///< per pixel: the ray stops at a surface
  double extension_m = 0;    ///< past the hit, along the ray [m]
  Observer(DenseGrid<std::uint8_t>& f, const RayTable& r, const Pose& T_world_camera)
      : flags(f),
        rays(r),
        R_world_camera(T_world_camera.linear()),
        t_world_camera(T_world_camera.translation()) {}

  Vec3 point(std::size_t pixel, double z) const {
    const auto& xy = rays.xy[pixel];
    return R_world_camera * Vec3(xy.x() * z, xy.y() * z, z) + t_world_camera;
  }
  // Walks the ray of `pixel` between two z-depths; returns the cells visited.
  std::size_t walk(std::size_t pixel, double z_from, double z_to) {
    std::uint8_t* data = flags.data();
    const GridSpec& spec = flags.spec();
    const Vec3 from = point(pixel, z_from), to = point(pixel, z_to);
    const CellIndex cell = spec.cell_of(from);
    if (cell == spec.cell_of(to)) {  // most leaf segments: the last cell or two before the hit
      if (!spec.contains(cell)) return 0;
      mark(data + spec.linear(cell));
      return 1;
    }
    const int n = truth_detail::walk_segment_linear(
        spec, from, to, [data](std::size_t index) { mark(data + index); });
    return std::size_t(n);
  }
  // The reference's walk: evg::walk_segment as it is.
  std::size_t walk_plain(std::size_t pixel, double z_from, double z_to) {
    std::uint8_t* data = flags.data();
    const GridSpec& spec = flags.spec();
    return std::size_t(walk_segment(spec, point(pixel, z_from), point(pixel, z_to),
                                    [&](const CellIndex& c, double, double) {
                                      mark(data + spec.linear(c));
                                      return true;
                                    }));
  }
  // The pixel's own ray from z_from to its end (plus the extension past a hit).
  std::size_t walk_leaf(std::size_t pixel, double z_from, bool plain = false) {
    double z_to = end_z[pixel];
    if (hit[pixel]) {
      const auto& xy = rays.xy[pixel];
      z_to += extension_m / std::sqrt(1.0 + double(xy.squaredNorm()));
    }
    if (!(z_to > z_from)) return 0;
    return plain ? walk_plain(pixel, z_from, z_to) : walk(pixel, z_from, z_to);
  }
  void set_ends(const ImageF& depth, const ObservedParams& params);
};

void Observer::set_ends(const ImageF& depth, const ObservedParams& params) {
  const std::size_t n = rays.xy.size();
  end_z.resize(n);
  hit.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    const float d = depth.data[p];
    if (!std::isfinite(d) || d < 0)
      throw InputError(
          "depth", 0,
          "pixel (" + std::to_string(p % rays.width) + ", " + std::to_string(p / rays.width) + ")",
          "depth must be finite and >= 0, got " + std::to_string(d));
    const double z_max = params.max_range_m / std::sqrt(1.0 + double(rays.xy[p].squaredNorm()));
    hit[p] = d > 0 && d <= z_max;
    end_z[p] = float(hit[p] ? d : z_max);
  }
}

void check_inputs(const CameraModel& model, const ImageF& depth, const ObservedParams& params) {
  params.validate();
  model.validate("mark_observed camera");
  if (depth.width != model.width || depth.height != model.height || depth.channels != 1)
    throw ShapeError("mark_observed: depth image is " + std::to_string(depth.width) + "x" +
                     std::to_string(depth.height) + "x" + std::to_string(depth.channels) +
                     ", the camera is " + std::to_string(model.width) + "x" +
                     std::to_string(model.height) + "x1");
}

struct Pyramid {
  std::vector<int> width, height;         ///< blocks per level
  std::vector<std::vector<float>> min_z;  ///< per level and block: nearest end [m]
  std::vector<double> z_valid;            ///< level L's rays are close enough below this [m]
};

Pyramid build_pyramid(const Observer& o, const ObservedParams& params, double cell_size) {
  Pyramid p;
  p.width.push_back(o.rays.width);
  p.height.push_back(o.rays.height);
  p.min_z.push_back(o.end_z);
  auto z_valid = [&](int level) {
    return params.ray_spacing_cells * cell_size / (double(1 << level) * o.rays.pitch);
  };
  p.z_valid.push_back(INFINITY);  // every pixel's own ray: the finest there is
  // Coarser levels while their valid depth still spans several cells.
  for (int level = 1; level <= 8 && z_valid(level) > 8 * cell_size; ++level) {
    const int w0 = p.width.back(), h0 = p.height.back(), w = (w0 + 1) / 2, h = (h0 + 1) / 2;
    std::vector<float> z(std::size_t(w) * h, INFINITY);
    const std::vector<float>& below = p.min_z.back();
    for (int y = 0; y < h0; ++y)
      for (int x = 0; x < w0; ++x) {
        float& m = z[std::size_t(y / 2) * w + x / 2];
        m = std::min(m, below[std::size_t(y) * w0 + x]);
      }
    p.width.push_back(w);
    p.height.push_back(h);
    p.min_z.push_back(std::move(z));
    p.z_valid.push_back(z_valid(level));
  }
  return p;
}

// Centre pixel of block b at `level` along one image axis of `size` pixels.
int block_centre(int b, int level, int size) {
  const int first = b << level, last = std::min(size, (b + 1) << level) - 1;
  return (first + last) / 2;
}

struct Counts {
  std::size_t segments = 0, visits = 0;
};

void descend(Observer& o, const Pyramid& p, int level, int bx, int by, double z_from,
             Counts& counts) {
  if (level == 0) {
    const std::size_t n = o.walk_leaf(std::size_t(by) * o.rays.width + bx, z_from);
    counts.segments += n > 0;
    counts.visits += n;
    return;
  }
  const double z_to =
      std::min<double>(p.min_z[level][std::size_t(by) * p.width[level] + bx], p.z_valid[level]);
  if (z_to > z_from) {
    const int u = block_centre(bx, level, o.rays.width), v = block_centre(by, level, o.rays.height);
    counts.visits += o.walk(std::size_t(v) * o.rays.width + u, z_from, z_to);
    ++counts.segments;
    z_from = z_to;
  }
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      const int cx = 2 * bx + dx, cy = 2 * by + dy;
      if (cx < p.width[level - 1] && cy < p.height[level - 1])
        descend(o, p, level - 1, cx, cy, z_from, counts);
    }
}

std::unique_ptr<Observer> make_observer(DenseGrid<std::uint8_t>& flags, const RayTable& table,
                                        const Pose& T_world_camera, const ImageF& depth,
                                        const ObservedParams& params) {
  auto o = std::make_unique<Observer>(flags, table, T_world_camera);
  o->extension_m = params.hit_extension_cells * flags.spec().cell_size;
  o->set_ends(depth, params);
  return o;
}

}  // namespace

void ObservedParams::validate() const {
  if (!(max_range_m > 0 && std::isfinite(max_range_m)))
    throw InputError("observed", 0, "max_range_m", "must be positive and finite");
  if (!(ray_spacing_cells > 0 && ray_spacing_cells <= 4))
    throw InputError("observed", 0, "ray_spacing_cells", "must be in (0, 4]");
  if (!(hit_extension_cells >= 0 && hit_extension_cells <= 1))
    throw InputError("observed", 0, "hit_extension_cells", "must be in [0, 1]");
}

void mark_observed(DenseGrid<std::uint8_t>& flags, const CameraModel& model,
                   const Pose& T_world_camera, const ImageF& depth, double max_range_m) {
  ObservedParams params;
  params.max_range_m = max_range_m;
  (void)mark_observed(flags, model, T_world_camera, depth, params);
}

ObservedStats mark_observed(DenseGrid<std::uint8_t>& flags, const CameraModel& model,
                            const Pose& T_world_camera, const ImageF& depth,
                            const ObservedParams& params) {
  check_inputs(model, depth, params);
  const auto table = ray_table(model);  // held: the cache may drop it meanwhile
  auto o = make_observer(flags, *table, T_world_camera, depth, params);
  const Pyramid p = build_pyramid(*o, params, flags.spec().cell_size);
  const int top = int(p.width.size()) - 1, blocks = p.width[top] * p.height[top];
  std::atomic<std::size_t> segments{0}, visits{0};
  tbb::parallel_for(0, blocks, [&](int b) {
    Counts counts;
    descend(*o, p, top, b % p.width[top], b / p.width[top], 0.0, counts);
    segments += counts.segments;
    visits += counts.visits;
  });
  return {segments.load(), visits.load()};
}

ObservedStats mark_observed_reference(DenseGrid<std::uint8_t>& flags, const CameraModel& model,
                                      const Pose& T_world_camera, const ImageF& depth,
                                      const ObservedParams& params) {
  check_inputs(model, depth, params);
  const auto table = ray_table(model);
  auto o = make_observer(flags, *table, T_world_camera, depth, params);
  ObservedStats stats;
  for (std::size_t pixel = 0; pixel < o->end_z.size(); ++pixel) {
    const std::size_t n = o->walk_leaf(pixel, 0.0, true);
    stats.segments += n > 0;
    stats.cell_visits += n;
  }
  return stats;
}

}  // namespace evg::sim
