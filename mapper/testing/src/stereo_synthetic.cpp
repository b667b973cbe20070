#include "evg/testing/stereo_synthetic.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace evg::mapper {
namespace {

std::uint32_t hash3(std::int64_t x, std::int64_t y, std::uint32_t seed) {
  std::uint64_t h =
      std::uint64_t(x) * 0x9E3779B97F4A7C15ull ^ std::uint64_t(y) * 0xC2B2AE3D27D4EB4Full;
  h ^= seed * 0x165667B19E3779F9ull;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 32;
  return std::uint32_t(h);
}

// Smooth value noise in [0, 1] for channel c at texture coordinates (u, v) in cells.
double value_noise(double u, double v, std::uint32_t seed) {
  const double fu = std::floor(u), fv = std::floor(v);
  const double a = u - fu, b = v - fv;
  const double su = a * a * (3 - 2 * a), sv = b * b * (3 - 2 * b);
  auto lattice = [&](double x, double y) {
    return (hash3(std::int64_t(x), std::int64_t(y), seed) & 0xFFFF) / 65535.0;
  };
  const double top = (1 - su) * lattice(fu, fv) + su * lattice(fu + 1, fv);
  const double bottom = (1 - su) * lattice(fu, fv + 1) + su * lattice(fu + 1, fv + 1);
  return (1 - sv) * top + sv * bottom;
}

Vec3 texture(const SyntheticPlane& p, const Vec3& x_world) {
  const Vec3 axis_v = p.normal.cross(p.axis_u);
  const double u = (x_world - p.point).dot(p.axis_u) / p.texture_cell_m;
  const double v = (x_world - p.point).dot(axis_v) / p.texture_cell_m;
  Vec3 rgb;
  for (int c = 0; c < 3; ++c) {
    const std::uint32_t s = p.seed * 3 + c;
    const double n = 0.6 * value_noise(u, v, s) + 0.4 * value_noise(u * 0.37, v * 0.37, s + 99);
    rgb[c] = 127.5 + p.contrast * 255.0 * (n - 0.5) * 1.4;
  }
  return rgb;
}

// Nearest plane hit along a ray: colour and distance, or t = infinity.
std::pair<Vec3, double> trace(const SyntheticScene& scene, const Vec3& o, const Vec3& d) {
  double best_t = std::numeric_limits<double>::infinity();
  Vec3 colour(0, 0, 0);
  for (const SyntheticPlane& p : scene.planes) {
    const double denom = p.normal.dot(d);
    if (std::abs(denom) < 1e-12) continue;
    const double t = p.normal.dot(p.point - o) / denom;
    if (t > 1e-6 && t < best_t) best_t = t, colour = texture(p, o + t * d);
  }
  return {colour, best_t};
}

}  // namespace

SyntheticScene SyntheticScene::wall(double distance_m, double texture_cell_m) {
  SyntheticScene s;
  SyntheticPlane p;
  p.point = Vec3(distance_m, 0, 0);
  p.texture_cell_m = texture_cell_m;
  s.planes.push_back(p);
  return s;
}

SyntheticScene SyntheticScene::corridor(double floor_z, double ahead_m, double half_width_m) {
  SyntheticScene s;
  s.planes.push_back({Vec3(0, 0, floor_z), Vec3(0, 0, 1), Vec3(1, 0, 0), 0.012, 1.0, 11});
  s.planes.push_back({Vec3(ahead_m, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), 0.015, 1.0, 12});
  s.planes.push_back({Vec3(0, half_width_m, 0), Vec3(0, -1, 0), Vec3(1, 0, 0), 0.015, 1.0, 13});
  s.planes.push_back({Vec3(0, -half_width_m, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), 0.015, 1.0, 14});
  return s;
}

SyntheticShot render_synthetic(const SyntheticScene& scene, const Rig& rig, const Pose& T_world_rig,
                               const std::vector<SyntheticCameraEffects>& effects) {
  SyntheticShot shot;
  for (std::size_t i = 0; i < rig.size(); ++i) {
    const CameraModel& m = rig.cameras[i].model;
    const Pose T_world_camera = rig.T_world_camera(T_world_rig, i);
    const SyntheticCameraEffects fx = i < effects.size() ? effects[i] : SyntheticCameraEffects{};
    ImageU8 img(m.width, m.height, 3);
    ImageF depth(m.width, m.height, 1, 0.0f);
    tbb::parallel_for(0, m.height, [&](int v) {
      for (int u = 0; u < m.width; ++u) {
        Vec3 sum(0, 0, 0);
        for (int s = 0; s < 4; ++s) {
          const Vec2 px(u - fx.shift_px.x() + 0.25 * (s % 2 ? 1 : -1),
                        v - fx.shift_px.y() + 0.25 * (s / 2 ? 1 : -1));
          const Vec3 ray_camera = m.ray(px);
          const auto [rgb, t] =
              trace(scene, T_world_camera.translation(), T_world_camera.linear() * ray_camera);
          sum += rgb;
        }
        const Vec3 centre_ray = m.ray(Vec2(u, v));
        const auto hit =
            trace(scene, T_world_camera.translation(), T_world_camera.linear() * centre_ray);
        if (std::isfinite(hit.second)) depth.at(u, v) = float(hit.second * centre_ray.z());
        for (int c = 0; c < 3; ++c)
          img.at(u, v, c) =
              std::uint8_t(std::clamp(std::lround(sum[c] / 4 + fx.brightness), 0L, 255L));
      }
    });
    shot.images.push_back(std::move(img));
    shot.depth.push_back(std::move(depth));
  }
  return shot;
}

double synthetic_correct_fraction(const ViewRanges& ranges, const Rig& rig,
                                  const SyntheticShot& shot, const Pose& T_world_rig,
                                  double tol_px) {
  int correct = 0, total = 0;
  for (const RangedFeature& f : ranges.features) {
    const RigCamera& cam = rig.cameras.at(std::size_t(f.camera));
    double baseline = 0;
    for (const RigCamera& other : rig.cameras)
      baseline = std::max(
          baseline, (other.T_rig_camera.translation() - cam.T_rig_camera.translation()).norm());
    const int u = int(std::lround(f.pixel.x())), v = int(std::lround(f.pixel.y()));
    if (u < 0 || v < 0 || u >= cam.model.width || v >= cam.model.height) continue;
    const double z_true = shot.depth.at(std::size_t(f.camera)).at(u, v);
    if (!(z_true > 0)) continue;
    const Vec3 axis = T_world_rig.linear() * cam.T_rig_camera.linear().col(2);
    const double z = f.best_range() * f.direction_world.dot(axis);
    ++total;
    correct +=
        f.best >= 0 && std::abs(z - z_true) <= tol_px * z_true * z_true / (cam.model.fx * baseline);
  }
  return total ? double(correct) / total : 0.0;
}

Rig small_equilateral_rig() {
  EquilateralRigParams p;
  p.width = 320;
  p.height = 240;
  return make_equilateral_rig(p);
}

}  // namespace evg::mapper
