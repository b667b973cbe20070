// Renderer: the Embree scene, the per-camera ray and projector-pattern caches, tiles spread
// over the cores with TBB (render_trace.cpp traces them), the camera response, single rays.
#include "evg/sim/render.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <utility>

#include "evg/core/error.hpp"
#include "evg/sim/camera_response.hpp"
#include "render_internal.hpp"

namespace evg::sim {
namespace {

using render_detail::DirectionTable;
using render_detail::Frame;
using render_detail::Shader;
using render_detail::TileContext;

constexpr int kTilePx = render_detail::kTilePx;

bool same_model(const CameraModel& a, const CameraModel& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.k1 == b.k1 && a.k2 == b.k2;
}

DirectionTable make_directions(const CameraModel& m) {
  DirectionTable table(std::size_t(m.width) * m.height);
  tbb::parallel_for(0, m.height, [&](int y) {
    for (int x = 0; x < m.width; ++x)
      table[std::size_t(y) * m.width + x] = m.ray(Vec2(x, y)).cast<float>();
  });
  return table;
}

Frame make_frame(const CameraModel& model, const Pose& T_world_camera) {
  return {T_world_camera.linear().cast<float>(), T_world_camera.translation().cast<float>(),
          model.width, model.height};
}

LinearImages allocate(const CameraModel& m, bool textured) {
  LinearImages out;
  out.plain = ImageF(m.width, m.height, 3);
  if (textured) out.textured = ImageF(m.width, m.height, 3);
  out.depth = ImageF(m.width, m.height, 1, 0.0f);
  out.material = ImageU8(m.width, m.height, 1, 255);
  out.instance = ImageU16(m.width, m.height, 1, 0);
  return out;
}

}  // namespace

struct Renderer::Impl {
  Impl(const World& w, const RenderSettings& s) : world(w), settings(s), embree(w) {}
  const World& world;
  RenderSettings settings;
  render_detail::EmbreeScene embree;

  // Caches shared by concurrent renders. Built outside the lock: the builders use TBB, and a
  // thread waiting in a parallel loop may pick up another render that wants this lock.
  mutable std::mutex mutex;
  mutable std::vector<std::pair<CameraModel, std::shared_ptr<const DirectionTable>>> directions;
  mutable std::shared_ptr<const ProjectorPattern> pattern;

  std::shared_ptr<const DirectionTable> directions_for(const CameraModel& model) const {
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (const auto& [m, table] : directions)
        if (same_model(m, model)) return table;
    }
    auto table = std::make_shared<const DirectionTable>(make_directions(model));
    std::lock_guard<std::mutex> lock(mutex);
    constexpr std::size_t kMaxCameras = 16;  // ~3.5 MiB each at 640 x 480
    if (directions.size() >= kMaxCameras) directions.erase(directions.begin());
    directions.emplace_back(model, table);
    return table;
  }

  std::shared_ptr<const ProjectorPattern> pattern_for(const ProjectorParams& params) const {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (pattern && pattern->same_pattern(params)) return pattern;
    }
    auto built = std::make_shared<const ProjectorPattern>(params);
    std::lock_guard<std::mutex> lock(mutex);
    pattern = built;
    return built;
  }
};

void RenderSettings::validate(const std::string& where) const {
  if (albedo_samples != 1 && albedo_samples != 4)
    throw InputError(where, 0, "albedo_samples",
                     "must be 1 or 4, got " + std::to_string(albedo_samples));
}

std::uint64_t textured_noise_seed(std::uint64_t noise_seed) {
  return noise_seed ^ 0xA5A5'5A5A'C3C3'3C3Cull;
}

Renderer::Renderer(const World& world, const RenderSettings& settings) {
  settings.validate();
  impl_ = std::make_unique<Impl>(world, settings);
}

Renderer::~Renderer() = default;

int Renderer::packet_width() const { return impl_->embree.packet_width(); }

LinearImages Renderer::render_linear(const CameraModel& model, const Pose& T_world_camera,
                                     const std::optional<Pose>& T_world_projector,
                                     const ProjectorParams& projector) const {
  model.validate("camera");
  const bool lit_by_projector = T_world_projector && projector.enabled;
  const auto pattern = lit_by_projector ? impl_->pattern_for(projector) : nullptr;
  const auto table = impl_->directions_for(model);
  const Shader shader(impl_->world, impl_->settings, pattern.get(), T_world_projector,
                      projector.intensity);
  const Frame frame = make_frame(model, T_world_camera);
  LinearImages out = allocate(model, T_world_projector.has_value());
  const TileContext context{impl_->embree.scene(), shader, frame, *table, out};
  const int tiles_x = (model.width + kTilePx - 1) / kTilePx;
  const int tiles = tiles_x * ((model.height + kTilePx - 1) / kTilePx);
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles), [&](const tbb::blocked_range<int>& r) {
    for (int t = r.begin(); t < r.end(); ++t) {
      const int tx = (t % tiles_x) * kTilePx, ty = (t / tiles_x) * kTilePx;
      if (!impl_->settings.packets) {
        for (int y = ty; y < std::min(ty + kTilePx, model.height); ++y)
          for (int x = tx; x < std::min(tx + kTilePx, model.width); ++x)
            render_detail::trace_reference_pixel(context.scene, shader, frame, model, x, y, out);
      } else {
        render_detail::trace_tile(context, packet_width(), tx, ty);
      }
    }
  });
  impl_->embree.check("rendering");
  return out;
}

LinearImages Renderer::render_linear_reference(const CameraModel& model, const Pose& T_world_camera,
                                               const std::optional<Pose>& T_world_projector,
                                               const ProjectorParams& projector) const {
  model.validate("camera");
  std::unique_ptr<ProjectorPattern> pattern;
  if (T_world_projector && projector.enabled)
    pattern = std::make_unique<ProjectorPattern>(projector);
  const Shader shader(impl_->world, impl_->settings, pattern.get(), T_world_projector,
                      projector.intensity);
  const Frame frame = make_frame(model, T_world_camera);
  LinearImages out = allocate(model, T_world_projector.has_value());
  for (int y = 0; y < model.height; ++y)
    for (int x = 0; x < model.width; ++x)
      render_detail::trace_reference_pixel(impl_->embree.scene(), shader, frame, model, x, y, out);
  impl_->embree.check("rendering");
  return out;
}

RenderedImages Renderer::render(const RenderCamera& camera,
                                const std::optional<Pose>& T_world_projector,
                                const ProjectorParams& projector) const {
  validate_response(camera.imperfections);
  LinearImages linear =
      render_linear(camera.model, camera.T_world_camera, T_world_projector, projector);
  RenderedImages out;
  out.plain = apply_camera_response(linear.plain, camera.imperfections, camera.noise_seed);
  if (!linear.textured.empty())
    out.textured = apply_camera_response(linear.textured, camera.imperfections,
                                         textured_noise_seed(camera.noise_seed));
  out.depth = std::move(linear.depth);
  out.material = std::move(linear.material);
  out.instance = std::move(linear.instance);
  return out;
}

std::optional<RayHit> Renderer::intersect(const Vec3& origin, const Vec3& direction,
                                          double max_distance) const {
  const double length = direction.norm();
  if (!(length > 0) || !std::isfinite(length)) return std::nullopt;
  RTCRayHit query;
  const float tfar = float(std::min(max_distance, double(std::numeric_limits<float>::max())));
  render_detail::set_ray(query.ray, origin.cast<float>(), (direction / length).cast<float>(), tfar);
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(impl_->embree.scene(), &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  const Mesh& mesh = impl_->world.meshes[query.hit.geomID];
  const Eigen::Vector3i& tri = mesh.triangles[query.hit.primID];
  const Eigen::Vector3f n = (mesh.vertices[tri[1]] - mesh.vertices[tri[0]])
                                .cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
  RayHit hit;
  hit.distance = query.ray.tfar;
  hit.normal = n.cast<double>().normalized();
  hit.mesh = int(query.hit.geomID);
  hit.triangle = int(query.hit.primID);
  return hit;
}

}  // namespace evg::sim
