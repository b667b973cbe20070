// Renderer: primary rays in Embree packets over pixel tiles (TBB), shadow rays in packets per
// emitter, both lightings and depth from the same primary hits; plus the single-ray reference.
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

using render_detail::Emission;
using render_detail::Shader;
using render_detail::SurfacePoint;
using render_detail::Vec3f;
using DirectionTable = std::vector<Vec3f>;  ///< unit rays in the optical frame, row-major

constexpr int kTilePx = 16;  // 256 pixels: enough work per task, small enough to balance
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kEmitterClearance = 1e-3f;  // shadow rays stop this short of the emitter [m]

struct Frame {
  Eigen::Matrix3f R_world_camera;
  Vec3f origin;
  int width = 0, height = 0;
};

struct PixelRay {
  Vec3f dir, dx, dy;  ///< world: this pixel's unit ray and the next pixel's right and below
  float dir_z = 1;    ///< optical-axis component of the unit ray (z-depth = t * dir_z)
};

// `dir_camera(x, y)` gives the optical-frame ray; the neighbours feed the texture footprint
// (extrapolated past the last column and row so the footprint keeps its size there).
template <class DirFn>
PixelRay pixel_ray(const Frame& f, int x, int y, const DirFn& dir_camera) {
  const Vec3f d = dir_camera(x, y);
  Vec3f dx = d, dy = d;
  if (x + 1 < f.width)
    dx = dir_camera(x + 1, y);
  else if (x > 0)
    dx = 2 * d - dir_camera(x - 1, y);
  if (y + 1 < f.height)
    dy = dir_camera(x, y + 1);
  else if (y > 0)
    dy = 2 * d - dir_camera(x, y - 1);
  return {f.R_world_camera * d, f.R_world_camera * dx, f.R_world_camera * dy, d.z()};
}

void write_pixel(LinearImages& out, int x, int y, const SurfacePoint* s, const Vec3f& lit,
                 const Vec3f& projected, const Shader& shader) {
  Vec3f plain = shader.background(), textured = shader.background();
  if (s) {
    plain = s->albedo.cwiseProduct(lit + Vec3f::Constant(shader.ambient()));
    textured = plain + s->albedo.cwiseProduct(projected);
    out.depth.at(x, y) = s->depth;
    out.material.at(x, y) = s->material;
  }
  for (int c = 0; c < 3; ++c) {
    out.plain.at(x, y, c) = plain[c];
    if (!out.textured.empty()) out.textured.at(x, y, c) = textured[c];
  }
}

void intersect_n(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayHitNt<8>* r) {
  rtcIntersect8(valid, s, c, reinterpret_cast<RTCRayHit8*>(r));
}
void intersect_n(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayHitNt<16>* r) {
  rtcIntersect16(valid, s, c, reinterpret_cast<RTCRayHit16*>(r));
}
void occluded_n(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayNt<8>* r) {
  rtcOccluded8(valid, s, c, reinterpret_cast<RTCRay8*>(r));
}
void occluded_n(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayNt<16>* r) {
  rtcOccluded16(valid, s, c, reinterpret_cast<RTCRay16*>(r));
}

template <int N>
void set_ray(RTCRayNt<N>& ray, int i, const Vec3f& origin, const Vec3f& dir, float tfar) {
  ray.org_x[i] = origin.x(), ray.org_y[i] = origin.y(), ray.org_z[i] = origin.z();
  ray.dir_x[i] = dir.x(), ray.dir_y[i] = dir.y(), ray.dir_z[i] = dir.z();
  ray.tnear[i] = 0, ray.tfar[i] = tfar, ray.time[i] = 0;
  ray.mask[i] = ~0u, ray.id[i] = unsigned(i), ray.flags[i] = 0;
}

void set_ray(RTCRay& ray, const Vec3f& origin, const Vec3f& dir, float tfar) {
  ray.org_x = origin.x(), ray.org_y = origin.y(), ray.org_z = origin.z();
  ray.dir_x = dir.x(), ray.dir_y = dir.y(), ray.dir_z = dir.z();
  ray.tnear = 0, ray.tfar = tfar, ray.time = 0;
  ray.mask = ~0u, ray.id = 0, ray.flags = 0;
}

struct TileContext {
  RTCScene scene;
  const Shader& shader;
  const Frame& frame;
  const DirectionTable& directions;
  LinearImages& out;
};

// Shadow rays of one emitter for the lanes that face it, as one packet.
template <int N>
void shade_emitter(const TileContext& c, int emitter, const bool* hit, const SurfacePoint* s,
                   Vec3f* lit, Vec3f* projected) {
  alignas(64) RTCRayNt<N> shadow;
  alignas(64) int valid[N];
  Emission e[N];
  bool any = false;
  for (int i = 0; i < N; ++i) {
    valid[i] = 0;
    if (hit[i]) e[i] = c.shader.emission(s[i], emitter);
    const bool active = hit[i] && e[i].active;
    set_ray<N>(shadow, i, active ? Shader::shadow_origin(s[i]) : Vec3f::Zero(),
               active ? e[i].direction : Vec3f::UnitZ(),
               active ? e[i].distance - kEmitterClearance : -kInf);
    if (active) valid[i] = -1, any = true;
  }
  if (!any) return;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  occluded_n(valid, c.scene, &context, &shadow);
  Vec3f* sum = c.shader.is_projector(emitter) ? projected : lit;
  for (int i = 0; i < N; ++i)
    if (valid[i] && shadow.tfar[i] >= 0) sum[i] += e[i].irradiance;  // Embree sets -inf if hit
}

template <int PW, int PH>
void trace_packet(const TileContext& c, int x0, int y0) {
  constexpr int N = PW * PH;
  const Frame& f = c.frame;
  auto table = [&](int x, int y) { return c.directions[std::size_t(y) * f.width + x]; };
  alignas(64) RTCRayHitNt<N> primary;
  alignas(64) int valid[N];
  PixelRay rays[N];
  for (int i = 0; i < N; ++i) {
    const int x = x0 + i % PW, y = y0 + i / PW;
    valid[i] = (x < f.width && y < f.height) ? -1 : 0;
    if (valid[i]) rays[i] = pixel_ray(f, x, y, table);
    set_ray<N>(primary.ray, i, f.origin, valid[i] ? rays[i].dir : Vec3f::UnitZ(),
               valid[i] ? kInf : -kInf);
    primary.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // neighbouring pixels: coherent rays
  intersect_n(valid, c.scene, &context, &primary);
  bool hit[N];
  SurfacePoint s[N];
  Vec3f lit[N], projected[N];
  for (int i = 0; i < N; ++i) {
    lit[i] = projected[i] = Vec3f::Zero();
    hit[i] = valid[i] && primary.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
    if (!hit[i]) continue;
    const Vec3f Ng(primary.hit.Ng_x[i], primary.hit.Ng_y[i], primary.hit.Ng_z[i]);
    s[i] = c.shader.surface(f.origin, rays[i].dir, primary.ray.tfar[i], Ng, primary.hit.geomID[i],
                            primary.hit.primID[i], primary.hit.u[i], primary.hit.v[i], rays[i].dx,
                            rays[i].dy, rays[i].dir_z);
  }
  for (int e = 0; e < c.shader.emitter_count(); ++e) shade_emitter<N>(c, e, hit, s, lit, projected);
  for (int i = 0; i < N; ++i)
    if (valid[i])
      write_pixel(c.out, x0 + i % PW, y0 + i / PW, hit[i] ? &s[i] : nullptr, lit[i], projected[i],
                  c.shader);
}

template <int PW, int PH>
void trace_tile(const TileContext& c, int tx, int ty) {
  for (int y = ty; y < std::min(ty + kTilePx, c.frame.height); y += PH)
    for (int x = tx; x < std::min(tx + kTilePx, c.frame.width); x += PW)
      trace_packet<PW, PH>(c, x, y);
}

// One pixel with single rays: the plain algorithm the packet path must reproduce.
void trace_reference_pixel(RTCScene scene, const Shader& shader, const Frame& f,
                           const CameraModel& model, int x, int y, LinearImages& out) {
  auto ray_of = [&](int px, int py) { return Vec3f(model.ray(Vec2(px, py)).cast<float>()); };
  const PixelRay r = pixel_ray(f, x, y, ray_of);
  RTCRayHit primary;
  set_ray(primary.ray, f.origin, r.dir, kInf);
  primary.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(scene, &context, &primary);
  if (primary.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
    write_pixel(out, x, y, nullptr, Vec3f::Zero(), Vec3f::Zero(), shader);
    return;
  }
  const Vec3f Ng(primary.hit.Ng_x, primary.hit.Ng_y, primary.hit.Ng_z);
  const SurfacePoint s =
      shader.surface(f.origin, r.dir, primary.ray.tfar, Ng, primary.hit.geomID, primary.hit.primID,
                     primary.hit.u, primary.hit.v, r.dx, r.dy, r.dir_z);
  Vec3f lit = Vec3f::Zero(), projected = Vec3f::Zero();
  for (int e = 0; e < shader.emitter_count(); ++e) {
    const Emission em = shader.emission(s, e);
    if (!em.active) continue;
    RTCRay shadow;
    set_ray(shadow, Shader::shadow_origin(s), em.direction, em.distance - kEmitterClearance);
    rtcOccluded1(scene, &context, &shadow);
    if (shadow.tfar >= 0) (shader.is_projector(e) ? projected : lit) += em.irradiance;
  }
  write_pixel(out, x, y, &s, lit, projected, shader);
}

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
  const bool wide = impl_->settings.packets && packet_width() == 16;
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles), [&](const tbb::blocked_range<int>& r) {
    for (int t = r.begin(); t < r.end(); ++t) {
      const int tx = (t % tiles_x) * kTilePx, ty = (t / tiles_x) * kTilePx;
      if (!impl_->settings.packets) {
        for (int y = ty; y < std::min(ty + kTilePx, model.height); ++y)
          for (int x = tx; x < std::min(tx + kTilePx, model.width); ++x)
            trace_reference_pixel(context.scene, shader, frame, model, x, y, out);
      } else if (wide) {
        trace_tile<4, 4>(context, tx, ty);
      } else {
        trace_tile<4, 2>(context, tx, ty);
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
      trace_reference_pixel(impl_->embree.scene(), shader, frame, model, x, y, out);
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
  return out;
}

std::optional<RayHit> Renderer::intersect(const Vec3& origin, const Vec3& direction,
                                          double max_distance) const {
  const double length = direction.norm();
  if (!(length > 0) || !std::isfinite(length)) return std::nullopt;
  RTCRayHit query;
  const float tfar = float(std::min(max_distance, double(std::numeric_limits<float>::max())));
  set_ray(query.ray, origin.cast<float>(), (direction / length).cast<float>(), tfar);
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
