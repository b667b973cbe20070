// Tracing pixels: primary rays in Embree packets, one shadow-ray packet per emitter, both
// lightings and depth written from the same primary hits; and the single-ray reference pixel.
#include <algorithm>
#include <limits>

#include "render_internal.hpp"

namespace evg::sim::render_detail {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kEmitterClearance = 1e-3f;  // shadow rays stop this short of the emitter [m]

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
    out.instance.at(x, y) = s->instance;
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
void trace_tile_of(const TileContext& c, int tx, int ty) {
  for (int y = ty; y < std::min(ty + kTilePx, c.frame.height); y += PH)
    for (int x = tx; x < std::min(tx + kTilePx, c.frame.width); x += PW)
      trace_packet<PW, PH>(c, x, y);
}

}  // namespace

void set_ray(RTCRay& ray, const Vec3f& origin, const Vec3f& dir, float tfar) {
  ray.org_x = origin.x(), ray.org_y = origin.y(), ray.org_z = origin.z();
  ray.dir_x = dir.x(), ray.dir_y = dir.y(), ray.dir_z = dir.z();
  ray.tnear = 0, ray.tfar = tfar, ray.time = 0;
  ray.mask = ~0u, ray.id = 0, ray.flags = 0;
}

void trace_tile(const TileContext& c, int packet_width, int tx, int ty) {
  if (packet_width == 16)
    trace_tile_of<4, 4>(c, tx, ty);
  else
    trace_tile_of<4, 2>(c, tx, ty);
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

}  // namespace evg::sim::render_detail
