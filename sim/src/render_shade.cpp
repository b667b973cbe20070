// The shading model (docs/rendering.md): albedo x (ambient + lights with shadows), plus the
// projector's pattern for the textured image; texture antialiasing by footprint sampling.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

#include "render_internal.hpp"

namespace evg::sim::render_detail {
namespace {

// Rotated-grid sample offsets within the pixel [px]: four samples that cover both axes at
// four distinct positions, the classic cheap box-filter supersampling pattern.
constexpr std::array<std::array<float, 2>, 4> kFootprintSamples{
    {{-0.125f, -0.375f}, {0.375f, -0.125f}, {0.125f, 0.375f}, {-0.375f, 0.125f}}};
static_assert(kFootprintSamples.size() == 4, "surface_albedo4 takes a pixel's samples at once");

// Longest footprint axis sampled [m]: at grazing angles the footprint grows without bound,
// and averaging over more than this would smear pattern the pixel could still resolve.
constexpr float kMaxFootprint = 0.05f;

// Where a neighbouring pixel's ray meets the hit's tangent plane, relative to the hit.
Vec3f footprint_axis(const Vec3f& origin, const Vec3f& p, const Vec3f& n, const Vec3f& ray) {
  const float denom = ray.dot(n);
  if (std::abs(denom) < 1e-6f) return Vec3f::Zero();
  const float t = (p - origin).dot(n) / denom;
  if (!(t > 0)) return Vec3f::Zero();
  Vec3f axis = origin + t * ray - p;
  const float length = axis.norm();
  if (length > kMaxFootprint) axis *= kMaxFootprint / length;
  return axis;
}

// uv offset of a surface offset, through the triangle's edge basis (least squares in plane).
Eigen::Vector2f uv_offset(const Mesh& mesh, unsigned prim, const Vec3f& dp) {
  const Eigen::Vector3i& tri = mesh.triangles[prim];
  const Vec3f e1 = mesh.vertices[tri[1]] - mesh.vertices[tri[0]];
  const Vec3f e2 = mesh.vertices[tri[2]] - mesh.vertices[tri[0]];
  Eigen::Matrix2f gram;
  gram << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
  const Eigen::Vector2f ab = gram.inverse() * Eigen::Vector2f(e1.dot(dp), e2.dot(dp));
  const Eigen::Vector2f du = mesh.uvs[tri[1]] - mesh.uvs[tri[0]];
  const Eigen::Vector2f dv = mesh.uvs[tri[2]] - mesh.uvs[tri[0]];
  return ab.x() * du + ab.y() * dv;
}

Vec3f albedo_at(const World& world, const Material& m, const Vec3f& p, const Vec3f& n,
                const Eigen::Vector2f& uv) {
  return surface_albedo(world, m, p.cast<double>(), n.cast<double>(), uv).cast<float>();
}

}  // namespace

Shader::Shader(const World& world, const RenderSettings& settings, const ProjectorPattern* pattern,
               const std::optional<Pose>& T_world_projector, double projector_intensity)
    : world_(world),
      settings_(settings),
      pattern_(T_world_projector ? pattern : nullptr),
      R_projector_world_(Eigen::Matrix3f::Identity()),
      projector_position_(Vec3f::Zero()),
      projector_intensity_(float(projector_intensity)),
      ambient_(float(world.ambient)),
      background_(world.background.cast<float>()) {
  for (const Light& light : world.lights)
    lights_.push_back(
        {light.position.cast<float>(), (light.colour * light.intensity).cast<float>()});
  if (pattern_) {
    R_projector_world_ = T_world_projector->linear().transpose().cast<float>();
    projector_position_ = T_world_projector->translation().cast<float>();
  }
}

SurfacePoint Shader::surface(const Vec3f& origin, const Vec3f& dir, float t, const Vec3f& Ng,
                             unsigned geom, unsigned prim, float u, float v, const Vec3f& ray_dx,
                             const Vec3f& ray_dy, float dir_z_camera) const {
  const Mesh& mesh = world_.meshes[geom];
  SurfacePoint s;
  s.p_world = origin + t * dir;
  s.normal = Ng.normalized();
  if (s.normal.dot(dir) > 0) s.normal = -s.normal;
  s.depth = t * dir_z_camera;
  s.material = std::uint8_t(mesh.material);
  s.instance = std::uint16_t(mesh.object + 1);
  Eigen::Vector2f uv = Eigen::Vector2f::Zero();
  if (!mesh.uvs.empty()) {
    const Eigen::Vector3i& tri = mesh.triangles[prim];
    uv = (1 - u - v) * mesh.uvs[tri[0]] + u * mesh.uvs[tri[1]] + v * mesh.uvs[tri[2]];
  }
  const Material& m = world_.materials[std::size_t(mesh.material)];
  if (settings_.albedo_samples <= 1 || m.pattern == Pattern::kPaint) {
    s.albedo = albedo_at(world_, m, s.p_world, s.normal, uv);
    return s;
  }
  const Vec3f dpdx = footprint_axis(origin, s.p_world, s.normal, ray_dx);
  const Vec3f dpdy = footprint_axis(origin, s.p_world, s.normal, ray_dy);
  std::array<Vec3, 4> points;
  std::array<Eigen::Vector2f, 4> uvs;
  for (std::size_t k = 0; k < kFootprintSamples.size(); ++k) {
    const auto& o = kFootprintSamples[k];
    const Vec3f dp = o[0] * dpdx + o[1] * dpdy;
    uvs[k] = mesh.uvs.empty() ? uv : Eigen::Vector2f(uv + uv_offset(mesh, prim, dp));
    points[k] = (s.p_world + dp).cast<double>();
  }
  const std::array<Vec3, 4> albedo =
      surface_albedo4(world_, m, points, s.normal.cast<double>(), uvs);
  Vec3f sum = Vec3f::Zero();
  for (const Vec3& a : albedo) sum += a.cast<float>();
  s.albedo = sum / float(kFootprintSamples.size());
  return s;
}

Emission Shader::emission(const SurfacePoint& s, int emitter) const {
  Emission e;
  const bool projector = is_projector(emitter);
  const Vec3f& position = projector ? projector_position_ : lights_[std::size_t(emitter)].position;
  const Vec3f to_emitter = position - s.p_world;
  const float r2 = to_emitter.squaredNorm();
  if (!(r2 > 1e-12f)) return e;
  e.distance = std::sqrt(r2);
  e.direction = to_emitter / e.distance;
  const float cosine = s.normal.dot(e.direction);
  if (!(cosine > 0)) return e;
  if (projector) {
    const float pattern = pattern_->sample(R_projector_world_ * (-to_emitter));
    if (!(pattern > 0)) return e;
    e.irradiance = Vec3f::Constant(projector_intensity_ * pattern * cosine / r2);
  } else {
    e.irradiance = lights_[std::size_t(emitter)].radiant * (cosine / r2);
  }
  e.active = true;
  return e;
}

Vec3f Shader::shadow_origin(const SurfacePoint& s) { return s.p_world + kShadowOffset * s.normal; }

}  // namespace evg::sim::render_detail
