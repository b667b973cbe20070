// evgrid's bodies and meshes as Bullet shapes.
#include "bullet_shapes.hpp"

#include <LinearMath/btConvexHullComputer.h>

#include <algorithm>
#include <limits>

#include "evg/core/error.hpp"

namespace evg::physics::detail {

btTransform to_bt(const Pose& T) {
  const Mat3 R = T.linear();
  const btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                          R(2, 2));
  return btTransform(basis, to_bt(Vec3(T.translation())));
}

Pose from_bt(const btTransform& T) {
  Pose out = Pose::Identity();
  const btMatrix3x3& B = T.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = B[r][c];
  out.translation() = from_bt(T.getOrigin());
  return out;
}

std::vector<StaticShape> make_static_shapes(const std::vector<StaticMesh>& statics) {
  std::vector<StaticShape> shapes;
  for (std::size_t m = 0; m < statics.size(); ++m) {
    const StaticMesh& mesh = statics[m];
    validate(mesh);
    if (mesh.triangles.empty()) continue;
    StaticShape s;
    s.mesh = int(m);
    s.triangles = std::make_unique<btTriangleMesh>();
    const auto vertex = [&](int i) { return to_bt(mesh.vertices[i].cast<double>()); };
    for (const Eigen::Vector3i& t : mesh.triangles)
      s.triangles->addTriangle(vertex(t[0]), vertex(t[1]), vertex(t[2]));
    // Triangle shapes have no thickness and no margin: thin and open surfaces collide as drawn.
    s.shape = std::make_unique<btBvhTriangleMeshShape>(s.triangles.get(), true);
    shapes.push_back(std::move(s));
  }
  return shapes;
}

namespace {

/// Margin for a part whose smallest extent is `size` [m]: kConvexMargin, less for tiny parts.
double margin_for(double size) { return std::min(kConvexMargin, 0.1 * size); }

/// The part's shape and its frame in the body (hulls are recentred on their centroid so that
/// the child's origin is its centre of mass, as btCompoundShape assumes).
std::unique_ptr<btCollisionShape> part_shape(const ConvexPart& p, btTransform& T_body_child,
                                             double& min_size) {
  T_body_child = to_bt(p.T_body_part);
  switch (p.kind) {
    case ConvexPart::Kind::kBox: {
      min_size = 2.0 * p.half_extents.minCoeff();
      auto box = std::make_unique<btBoxShape>(to_bt(p.half_extents));
      box->setMargin(margin_for(min_size));  // inside the half extents
      return box;
    }
    case ConvexPart::Kind::kCylinder: {
      min_size = std::min(2.0 * p.radius_m, p.height_m);
      auto cylinder =
          std::make_unique<btCylinderShapeZ>(btVector3(p.radius_m, p.radius_m, p.height_m / 2));
      cylinder->setMargin(margin_for(min_size));  // inside the radius and height
      return cylinder;
    }
    case ConvexPart::Kind::kHull: {
      const Hull full = convex_hull(p.points);
      const Vec3 size = [&] {
        Vec3 lo = full.vertices[0], hi = full.vertices[0];
        for (const Vec3& v : full.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
        return Vec3(hi - lo);
      }();
      min_size = size.minCoeff();
      // The hull is shrunk by the margin Bullet adds back around it.
      std::vector<Vec3> centred;
      for (const Vec3& v : full.vertices) centred.push_back(v - full.centroid);
      btConvexHullComputer computer;
      const double shrink = computer.compute(centred.front().data(), int(sizeof(Vec3)),
                                             int(centred.size()), margin_for(min_size), 0.25);
      auto hull = std::make_unique<btConvexHullShape>();
      for (int i = 0; i < computer.vertices.size(); ++i)
        hull->addPoint(computer.vertices[i], false);
      hull->recalcLocalAabb();
      hull->setMargin(shrink);  // GJK adds it back: the surface is where the model's is
      T_body_child = T_body_child * btTransform(btMatrix3x3::getIdentity(), to_bt(full.centroid));
      return hull;
    }
  }
  throw InputError("body", 0, "kind", "unknown part kind");
}

}  // namespace

BodyShape make_body_shape(const Body& body) {
  validate(body);
  BodyShape s;
  btCompoundShape parts_at_body(false, int(body.parts.size()));
  std::vector<btTransform> T_body_child(body.parts.size());
  std::vector<btScalar> masses;
  double total_volume = 0.0;
  for (const ConvexPart& p : body.parts) total_volume += part_volume(p);
  s.min_size_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < body.parts.size(); ++i) {
    double size = 0.0;
    s.parts.push_back(part_shape(body.parts[i], T_body_child[i], size));
    s.min_size_m = std::min(s.min_size_m, size);
    parts_at_body.addChildShape(T_body_child[i], s.parts.back().get());
    masses.push_back(body.mass_kg * part_volume(body.parts[i]) / total_volume);
  }
  if (body.parts.size() == 1) {
    // One convex part is the body's shape itself, with its own frame: Bullet sweeps convex
    // shapes for continuous collision, never compounds.
    s.T_body_com = T_body_child[0];
    s.parts[0]->calculateLocalInertia(body.mass_kg, s.inertia);
    return s;
  }
  parts_at_body.calculatePrincipalAxisTransform(masses.data(), s.T_body_com, s.inertia);
  // The rigid body's frame must be its principal axes at the centre of mass.
  s.compound = std::make_unique<btCompoundShape>(false, int(body.parts.size()));
  const btTransform T_com_body = s.T_body_com.inverse();
  for (std::size_t i = 0; i < body.parts.size(); ++i)
    s.compound->addChildShape(T_com_body * T_body_child[i], s.parts[i].get());
  return s;
}

}  // namespace evg::physics::detail
