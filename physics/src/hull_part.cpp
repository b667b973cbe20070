// A model's convex hull as one part, reduced to a bounded number of its own vertices.
#include <cmath>

#include "bullet_shapes.hpp"
#include "evg/core/error.hpp"
#include "evg/physics/settle.hpp"

namespace evg::physics {
namespace {

/// Directions to keep support points in: the six axes (so the bounding box stays exact),
/// then a Fibonacci spiral over the sphere, squashed by the hull's extents `size` so that on
/// an elongated model the kept points spread over its surface (the normal of an ellipsoid at
/// (a u, b v, c w) is along (u / a, v / b, w / c)), not bunch at its ends.
std::vector<Vec3> support_directions(int count, const Vec3& size) {
  std::vector<Vec3> dirs = {Vec3::UnitX(),  -Vec3::UnitX(), Vec3::UnitY(),
                            -Vec3::UnitY(), Vec3::UnitZ(),  -Vec3::UnitZ()};
  const int spiral = count - int(dirs.size());
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < spiral; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / spiral, r = std::sqrt(1.0 - z * z);
    const Vec3 u(r * std::cos(golden * i), r * std::sin(golden * i), z);
    dirs.push_back(u.cwiseQuotient(size).normalized());
  }
  return dirs;
}

/// Bullet's hull computer rounds its vertices to an internal integer grid (by some 1e-5 of the
/// model's size); snap each back to the model's nearest vertex, so the part is made of the
/// model's own points.
std::vector<Vec3> snapped(const std::vector<Vec3>& hull, const std::vector<Vec3>& model) {
  std::vector<Vec3> out;
  out.reserve(hull.size());
  for (const Vec3& h : hull) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < model.size(); ++i)
      if ((model[i] - h).squaredNorm() < (model[best] - h).squaredNorm()) best = i;
    out.push_back(model[best]);
  }
  return out;
}

}  // namespace

ConvexPart hull_part(const std::vector<Eigen::Vector3f>& vertices, int max_points) {
  if (max_points < 8) throw InputError("hull", 0, "max_points", "must be at least 8");
  std::vector<Vec3> points;
  points.reserve(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite())
      throw InputError("hull", 0, "vertices[" + std::to_string(i) + "]", "must be finite");
    points.push_back(vertices[i].cast<double>());
  }
  detail::Hull hull = detail::convex_hull(points);
  if (!(hull.volume_m3 > 0.0))
    throw InputError("hull", 0, "vertices",
                     "need at least four points that are not coplanar, got " +
                         std::to_string(vertices.size()) + " vertices");
  hull.vertices = snapped(hull.vertices, points);
  ConvexPart part;
  part.kind = ConvexPart::Kind::kHull;
  if (int(hull.vertices.size()) <= max_points) {
    part.points = hull.vertices;
    return part;
  }
  // Keep the hull's vertex that reaches furthest in each direction (ties: the first).
  std::vector<bool> kept(hull.vertices.size(), false);
  Vec3 lo = hull.vertices[0], hi = hull.vertices[0];
  for (const Vec3& v : hull.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  for (const Vec3& d : support_directions(max_points, hi - lo)) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < hull.vertices.size(); ++i)
      if (hull.vertices[i].dot(d) > hull.vertices[best].dot(d)) best = i;
    if (!kept[best]) part.points.push_back(hull.vertices[best]);
    kept[best] = true;
  }
  return part;
}

}  // namespace evg::physics
