#include "evg/sim/triangle_box.hpp"

#include <algorithm>
#include <cmath>

namespace evg::sim {
namespace {

// Projection of the triangle (vertices u relative to the box centre) onto axis L, against
// the box of half-extents h. With `perturbed`, exact ties are broken by the symbolic motion
// of the truth rule: first eps * (-normal), then eps^2 * (centroid - vertex).
bool separated_on(const Vec3& L, const std::array<Vec3, 3>& u, const Vec3& centroid,
                  const Vec3& normal, const Vec3& h, bool perturbed) {
  if (L.x() == 0.0 && L.y() == 0.0 && L.z() == 0.0) return false;
  const double r = h.x() * std::abs(L.x()) + h.y() * std::abs(L.y()) + h.z() * std::abs(L.z());
  const double p[3] = {L.dot(u[0]), L.dot(u[1]), L.dot(u[2])};
  const double p_max = std::max({p[0], p[1], p[2]});
  const double p_min = std::min({p[0], p[1], p[2]});
  if (p_max < -r || p_min > r) return true;
  if (!perturbed || (p_max != -r && p_min != r)) return false;
  const double lift = -L.dot(normal);  // first-order motion, the same for every vertex
  if (p_max == -r) {                   // the triangle touches the box from below along L
    if (lift != 0.0) return lift < 0.0;
    double shrink = -INFINITY;
    for (int i = 0; i < 3; ++i)
      if (p[i] == p_max) shrink = std::max(shrink, L.dot(centroid - u[i]));
    return shrink < 0.0;
  }
  if (lift != 0.0) return lift > 0.0;  // touches from above
  double shrink = INFINITY;
  for (int i = 0; i < 3; ++i)
    if (p[i] == p_min) shrink = std::min(shrink, L.dot(centroid - u[i]));
  return shrink > 0.0;
}

// The 13 axes of Akenine-Moller: box normals, triangle normal, box axes x triangle edges.
bool separated(const GridTriangle& t, const Vec3& box_centre, const Vec3& h, bool perturbed) {
  const std::array<Vec3, 3> u = {t.v[0] - box_centre, t.v[1] - box_centre, t.v[2] - box_centre};
  const Vec3 centroid = t.centroid - box_centre;
  for (int a = 0; a < 3; ++a)
    if (separated_on(Vec3::Unit(a), u, centroid, t.normal, h, perturbed)) return true;
  if (separated_on(t.normal, u, centroid, t.normal, h, perturbed)) return true;
  for (int e = 0; e < 3; ++e) {
    const Vec3 edge = t.v[(e + 1) % 3] - t.v[e];
    for (int a = 0; a < 3; ++a)
      if (separated_on(Vec3::Unit(a).cross(edge), u, centroid, t.normal, h, perturbed)) return true;
  }
  return false;
}

}  // namespace

GridTriangle GridTriangle::from_vertices(const Vec3& a, const Vec3& b, const Vec3& c) {
  GridTriangle t;
  t.v = {a, b, c};
  t.normal = (b - a).cross(c - a);
  t.centroid = (a + b + c) / 3.0;
  return t;
}

bool triangle_occupies_cell(const GridTriangle& t, const CellIndex& c) {
  const Vec3 centre = c.cast<double>() + Vec3::Constant(0.5);
  return !separated(t, centre, Vec3::Constant(0.5), true);
}

bool triangle_meets_closed_box(const GridTriangle& t, const Vec3& box_min, const Vec3& box_max) {
  return !separated(t, 0.5 * (box_min + box_max), 0.5 * (box_max - box_min), false);
}

void ClipPolygon::clip(int axis, double lo, double hi) {
  // One pass per plane: keep side(x) >= 0.
  auto pass = [&](double plane, double sign) {
    std::array<Vec3, 9> out;
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const Vec3& a = p[i];
      const Vec3& b = p[(i + 1) % n];
      const double da = sign * (a[axis] - plane), db = sign * (b[axis] - plane);
      if (da >= 0) out[m++] = a;
      if ((da >= 0) != (db >= 0) && m < 9) {
        Vec3 x = a + (b - a) * (da / (da - db));
        x[axis] = plane;  // exactly on the plane, whatever the rounding
        out[m++] = x;
      }
    }
    p = out;
    n = m;
  };
  if (n > 0) pass(lo, 1.0);
  if (n > 0) pass(hi, -1.0);
}

double ClipPolygon::area() const {
  Vec3 sum = Vec3::Zero();
  for (int i = 1; i + 1 < n; ++i) sum += (p[i] - p[0]).cross(p[i + 1] - p[0]);
  return 0.5 * sum.norm();
}

void ClipPolygon::range(int axis, double& lo, double& hi) const {
  lo = hi = p[0][axis];
  for (int i = 1; i < n; ++i) {
    lo = std::min(lo, p[i][axis]);
    hi = std::max(hi, p[i][axis]);
  }
}

ClipPolygon polygon_of(const GridTriangle& t) {
  ClipPolygon poly;
  poly.p[0] = t.v[0];
  poly.p[1] = t.v[1];
  poly.p[2] = t.v[2];
  poly.n = 3;
  return poly;
}

ClipPolygon clip_to_box(const GridTriangle& t, const Vec3& box_min, const Vec3& box_max) {
  ClipPolygon poly = polygon_of(t);
  for (int a = 0; a < 3; ++a) poly.clip(a, box_min[a], box_max[a]);
  return poly;
}

}  // namespace evg::sim
