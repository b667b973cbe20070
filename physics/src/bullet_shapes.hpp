#pragma once
// Private: evgrid's bodies and meshes as Bullet shapes, shared by settle and the robot check.
// Bullet is built in double precision here (bullet-float64), so btScalar is double.
#include <btBulletCollisionCommon.h>

#include <memory>
#include <vector>

#include "evg/physics/bodies.hpp"

namespace evg::physics::detail {

inline btVector3 to_bt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 from_bt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btTransform to_bt(const Pose& T);
Pose from_bt(const btTransform& T);

/// Collision margin of convex parts [m]: Bullet rounds edges by it; for boxes and cylinders it
/// lies inside the stated size, hulls are shrunk by it first, so sizes stay exact.
inline constexpr double kConvexMargin = 0.004;

/// One static mesh's triangles with their BVH (the mesh data must outlive the shape).
struct StaticShape {
  int mesh = -1;  ///< index into the input's statics
  std::unique_ptr<btTriangleMesh> triangles;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
};

/// Validates and builds every static mesh that has triangles (empty ones collide with nothing).
[[nodiscard]] std::vector<StaticShape> make_static_shapes(const std::vector<StaticMesh>& statics);

/// A body's shape: its one convex part, or a compound of its parts whose frame is their
/// principal axes at the centre of mass.
struct BodyShape {
  std::vector<std::unique_ptr<btCollisionShape>> parts;
  std::unique_ptr<btCompoundShape> compound;  ///< null for a body of one part
  btTransform T_body_com;                     ///< the shape's frame in the body frame
  [[nodiscard]] btCollisionShape* shape() const {
    return compound ? compound.get() : parts.front().get();
  }
  btVector3 inertia;      ///< principal moments [kg m^2]
  double min_size_m = 0;  ///< smallest extent of any part (for continuous collision)
};

/// Validates `body` and builds its shape; parts share the mass by volume.
[[nodiscard]] BodyShape make_body_shape(const Body& body);

/// A hull's vertices and volume, computed by Bullet's hull computer.
struct Hull {
  std::vector<Vec3> vertices;
  double volume_m3 = 0;
  Vec3 centroid = Vec3::Zero();  ///< of the solid
};
[[nodiscard]] Hull convex_hull(const std::vector<Vec3>& points, double shrink_m = 0.0);

}  // namespace evg::physics::detail
