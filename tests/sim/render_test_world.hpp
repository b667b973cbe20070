#pragma once
// Hand-built test worlds for the renderer tests: boxes and quads with known geometry, plus the
// analytic ray-box tests the expected images are computed from.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "evg/sim/world.hpp"

namespace evg::sim::test {

inline Material paint(const std::string& name, const Vec3& colour) {
  Material m;
  m.name = name;
  m.colour = colour;
  return m;
}

/// Axis-aligned box, triangles counter-clockwise seen from outside.
inline Mesh box_mesh(const Vec3& lo, const Vec3& hi, int material, const std::string& name) {
  Mesh mesh;
  mesh.name = name;
  mesh.material = material;
  for (int i = 0; i < 8; ++i)
    mesh.vertices.emplace_back(float(i & 1 ? hi.x() : lo.x()), float(i & 2 ? hi.y() : lo.y()),
                               float(i & 4 ? hi.z() : lo.z()));
  const Eigen::Vector3f centre = (0.5 * (lo + hi)).cast<float>();
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int a = 1 << ((axis + 1) % 3), b = 1 << ((axis + 2) % 3), s = side << axis;
      const int quad[4] = {s, s | a, s | a | b, s | b};
      for (const auto& tri : {Eigen::Vector3i(quad[0], quad[1], quad[2]),
                              Eigen::Vector3i(quad[0], quad[2], quad[3])}) {
        const auto& v = mesh.vertices;
        const Eigen::Vector3f n = (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]);
        const bool outward = n.dot(v[tri[0]] - centre) > 0;
        mesh.triangles.push_back(outward ? tri : Eigen::Vector3i(tri[0], tri[2], tri[1]));
      }
    }
  return mesh;
}

/// Parallelogram centre +- u +- v, facing u x v.
inline Mesh quad_mesh(const Vec3& centre, const Vec3& u, const Vec3& v, int material,
                      const std::string& name) {
  Mesh mesh;
  mesh.name = name;
  mesh.material = material;
  mesh.solid = false;
  for (const Vec3& p :
       {Vec3(centre - u - v), Vec3(centre + u - v), Vec3(centre + u + v), Vec3(centre - u + v)})
    mesh.vertices.push_back(p.cast<float>());
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

/// Entry distance of a ray into a box (slab test); nullopt if it misses.
inline std::optional<double> ray_box(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi,
                                     double t_max = 1e30) {
  double t0 = 0, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < lo[k] || o[k] > hi[k]) return std::nullopt;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a), t1 = std::min(t1, b);
    if (t0 > t1) return std::nullopt;
  }
  return t0;
}

/// Certain answers only: +1 the ray surely hits (a shrunk box), -1 surely misses (a grown
/// box), 0 too close to the silhouette to say.
inline int ray_box_certain(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi,
                           double margin, double t_max = 1e30) {
  const Vec3 m = Vec3::Constant(margin);
  if (ray_box(o, d, lo + m, hi - m, t_max)) return 1;
  if (!ray_box(o, d, lo - m, hi + m, t_max)) return -1;
  return 0;
}

/// Optical frame at `eye` looking at `target`, image x to the right of world up.
inline Pose look_at(const Vec3& eye, const Vec3& target) {
  const Vec3 z = (target - eye).normalized();
  const Vec3 x = z.cross(Vec3::UnitZ()).normalized();
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

}  // namespace evg::sim::test
