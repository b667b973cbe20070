#pragma once
// Meshes and bodies with known geometry, shared by the physics tests.
#include <array>
#include <string>
#include <vector>

#include "evg/physics/bodies.hpp"

namespace evg::physics::testing {

/// A closed axis-aligned box as triangles (counter-clockwise seen from outside).
inline StaticMesh box_mesh(const std::string& name, const Vec3& lo, const Vec3& hi) {
  StaticMesh m;
  m.name = name;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(float(i & 1 ? hi.x() : lo.x()), float(i & 2 ? hi.y() : lo.y()),
                            float(i & 4 ? hi.z() : lo.z()));
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

/// The floor: a 10 m x 10 m slab whose top is z = 0.
inline StaticMesh floor_slab() { return box_mesh("floor", Vec3(-5, -5, -0.1), Vec3(5, 5, 0)); }

/// An open, infinitely thin rectangle (two triangles) spanned by corner + u and corner + v.
inline StaticMesh quad_mesh(const std::string& name, const Vec3& corner, const Vec3& u,
                            const Vec3& v) {
  StaticMesh m;
  m.name = name;
  for (const Vec3& p : {corner, Vec3(corner + u), Vec3(corner + u + v), Vec3(corner + v)})
    m.vertices.push_back(p.cast<float>());
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

inline ConvexPart box_part(const Vec3& half, const Pose& T_body_part = Pose::Identity()) {
  ConvexPart p;
  p.kind = ConvexPart::Kind::kBox;
  p.half_extents = half;
  p.T_body_part = T_body_part;
  return p;
}

inline Body box_body(const std::string& name, const Vec3& half, const Pose& T_world_body,
                     double mass_kg = 1.0) {
  Body b;
  b.name = name;
  b.parts = {box_part(half)};
  b.mass_kg = mass_kg;
  b.T_world_body = T_world_body;
  return b;
}

/// The eight corners of a box of half extents `half` centred on the origin.
inline std::vector<Vec3> box_corners(const Vec3& half) {
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i)
    corners.emplace_back(i & 1 ? half.x() : -half.x(), i & 2 ? half.y() : -half.y(),
                         i & 4 ? half.z() : -half.z());
  return corners;
}

}  // namespace evg::physics::testing
