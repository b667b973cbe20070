// Checks of bodies and meshes, and the volumes that share a body's mass among its parts.
#include "evg/physics/bodies.hpp"

#include <LinearMath/btConvexHullComputer.h>

#include <cmath>
#include <sstream>

#include "bullet_shapes.hpp"
#include "evg/core/error.hpp"

namespace evg::physics {
namespace {

bool finite(const Vec3& v) { return v.allFinite(); }
bool finite(const Pose& T) { return T.matrix().allFinite(); }
bool positive(double x) { return std::isfinite(x) && x > 0.0; }

std::string text(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

std::string label(const std::string& kind, const std::string& name) {
  return kind + " " + (name.empty() ? std::string("(unnamed)") : "'" + name + "'");
}

void check_part(const ConvexPart& p, const std::string& file, const std::string& key) {
  const auto fail = [&](const std::string& field, const std::string& message) {
    throw InputError(file, 0, key + "." + field, message);
  };
  if (!finite(p.T_body_part)) fail("T_body_part", "must be finite");
  switch (p.kind) {
    case ConvexPart::Kind::kBox:
      if (!(finite(p.half_extents) && p.half_extents.minCoeff() > 0.0))
        fail("half_extents", "must be positive and finite, got " + text(p.half_extents));
      break;
    case ConvexPart::Kind::kCylinder:
      if (!positive(p.radius_m))
        fail("radius_m", "must be positive and finite, got " + std::to_string(p.radius_m));
      if (!positive(p.height_m))
        fail("height_m", "must be positive and finite, got " + std::to_string(p.height_m));
      break;
    case ConvexPart::Kind::kHull:
      if (p.points.size() < 4)
        fail("points", "a hull needs at least four points, got " + std::to_string(p.points.size()));
      for (std::size_t i = 0; i < p.points.size(); ++i)
        if (!finite(p.points[i])) fail("points[" + std::to_string(i) + "]", "must be finite");
      if (!(detail::convex_hull(p.points).volume_m3 > 0.0))
        fail("points", "are coplanar: the hull has no volume");
      break;
    default:
      fail("kind", "unknown part kind");
  }
}

}  // namespace

void validate(const Body& body) {
  const std::string file = label("body", body.name);
  if (body.parts.empty()) throw InputError(file, 0, "parts", "a body needs at least one part");
  if (!positive(body.mass_kg))
    throw InputError(file, 0, "mass_kg",
                     "must be positive and finite, got " + std::to_string(body.mass_kg));
  if (!finite(body.T_world_body)) throw InputError(file, 0, "T_world_body", "must be finite");
  for (std::size_t i = 0; i < body.parts.size(); ++i)
    check_part(body.parts[i], file, "parts[" + std::to_string(i) + "]");
}

void validate(const StaticMesh& mesh) {
  const std::string file = label("static mesh", mesh.name);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw InputError(file, 0, "vertices[" + std::to_string(i) + "]", "must be finite");
  const int n = int(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    if (t.minCoeff() < 0 || t.maxCoeff() >= n)
      throw InputError(file, 0, "triangles[" + std::to_string(i) + "]",
                       "vertex index out of range [0, " + std::to_string(n) + ")");
  }
}

double part_volume(const ConvexPart& part) {
  switch (part.kind) {
    case ConvexPart::Kind::kBox:
      return 8.0 * part.half_extents.prod();
    case ConvexPart::Kind::kCylinder:
      return kPi * part.radius_m * part.radius_m * part.height_m;
    case ConvexPart::Kind::kHull:
      return detail::convex_hull(part.points).volume_m3;
  }
  return 0.0;
}

namespace detail {

Hull convex_hull(const std::vector<Vec3>& points, double shrink_m) {
  Hull hull;
  if (points.size() < 4) return hull;
  btConvexHullComputer computer;
  // Vec3 is three packed doubles: the stride of a std::vector<Vec3> is sizeof(Vec3).
  computer.compute(points.front().data(), int(sizeof(Vec3)), int(points.size()), shrink_m,
                   shrink_m > 0.0 ? 0.25 : 0.0);
  for (int i = 0; i < computer.vertices.size(); ++i)
    hull.vertices.push_back(from_bt(computer.vertices[i]));
  if (hull.vertices.empty()) return hull;
  Vec3 reference = Vec3::Zero();
  for (const Vec3& v : hull.vertices) reference += v;
  reference /= double(hull.vertices.size());
  // Each face is a loop of edges; fan it into tetrahedra with the vertices' mean.
  double volume = 0.0;
  Vec3 moment = Vec3::Zero();
  for (int f = 0; f < computer.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &computer.edges[computer.faces[f]];
    std::vector<int> loop;
    const btConvexHullComputer::Edge* e = first;
    do {
      loop.push_back(e->getSourceVertex());
      e = e->getNextEdgeOfFace();
    } while (e != first && loop.size() <= std::size_t(computer.vertices.size()));
    for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
      const Vec3 a = hull.vertices[loop[0]] - reference, b = hull.vertices[loop[k]] - reference,
                 c = hull.vertices[loop[k + 1]] - reference;
      const double v = a.dot(b.cross(c)) / 6.0;
      volume += v;
      moment += v * (a + b + c) / 4.0;
    }
  }
  hull.volume_m3 = std::abs(volume);
  hull.centroid = volume != 0.0 ? Vec3(reference + moment / volume) : reference;
  // A flat point set gives a hull of no volume (the caller refuses it).
  if (hull.volume_m3 < 1e-15) hull.volume_m3 = 0.0;
  return hull;
}

}  // namespace detail
}  // namespace evg::physics
