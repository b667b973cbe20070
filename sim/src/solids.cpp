#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <map>
#include <string>

#include "evg/core/error.hpp"
#include "evg/sim/scene_solids.hpp"

namespace evg::sim {
namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const std::vector<Vec2>& poly) {
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) a += cross2(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * a;
}

bool is_convex_ccw(const std::vector<Vec2>& poly) {
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e0 = poly[(i + 1) % n] - poly[i], e1 = poly[(i + 2) % n] - poly[(i + 1) % n];
    if (cross2(e0, e1) <= 1e-12) return false;
  }
  return true;
}

Vec2 left_normal(const Vec2& d) { return Vec2(-d.y(), d.x()); }

/// Left offset of polyline vertex i (mitred at interior joints).
Vec2 mitre_offset(const std::vector<Vec2>& pts, bool closed, std::size_t i, double half) {
  const std::size_t n = pts.size();
  const bool has_prev = closed || i > 0, has_next = closed || i + 1 < n;
  const Vec2 n_prev = has_prev ? left_normal((pts[i] - pts[(i + n - 1) % n]).normalized()) : Vec2();
  const Vec2 n_next = has_next ? left_normal((pts[(i + 1) % n] - pts[i]).normalized()) : Vec2();
  if (!has_prev) return n_next * half;
  if (!has_next) return n_prev * half;
  const Vec2 m = (n_prev + n_next).normalized();
  const double c = m.dot(n_prev);
  if (!(c > 0.25))
    throw InputError("", 0, "points",
                     "wall turns back by more than 150 degrees at point " + std::to_string(i));
  return m * (half / c);
}

}  // namespace

Mesh make_prism(const std::vector<Vec2>& polygon, double z0, double z1, const Pose& T_world_local,
                double top_scale) {
  if (polygon.size() < 3) throw InputError("", 0, "polygon", "needs at least 3 corners");
  if (!(z1 > z0)) throw InputError("", 0, "height", "must be positive");
  if (!(top_scale > 0.0)) throw InputError("", 0, "top_scale", "must be positive");
  std::vector<Vec2> poly = polygon;
  if (signed_area(poly) < 0) std::reverse(poly.begin(), poly.end());
  if (!is_convex_ccw(poly)) throw InputError("", 0, "polygon", "must be convex");
  Vec2 centroid = Vec2::Zero();
  for (const auto& p : poly) centroid += p;
  centroid /= double(poly.size());
  const int n = int(poly.size());
  Mesh mesh;
  for (const auto& p : poly)
    mesh.vertices.push_back((T_world_local * Vec3(p.x(), p.y(), z0)).cast<float>());
  for (const auto& p : poly) {
    const Vec2 q = centroid + top_scale * (p - centroid);
    mesh.vertices.push_back((T_world_local * Vec3(q.x(), q.y(), z1)).cast<float>());
  }
  for (int i = 1; i + 1 < n; ++i) {
    mesh.triangles.emplace_back(0, i + 1, i);          // bottom, facing -z
    mesh.triangles.emplace_back(n, n + i, n + i + 1);  // top, facing +z
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.emplace_back(i, j, n + j);
    mesh.triangles.emplace_back(i, n + j, n + i);
  }
  return mesh;
}

Mesh make_box(const Vec3& size, const Pose& T_world_box) {
  if (!(size.minCoeff() > 0.0)) throw InputError("", 0, "size", "all edges must be positive");
  const double hx = size.x() / 2, hy = size.y() / 2;
  return make_prism({Vec2(-hx, -hy), Vec2(hx, -hy), Vec2(hx, hy), Vec2(-hx, hy)}, -size.z() / 2,
                    size.z() / 2, T_world_box);
}

std::vector<BoxPart> chair_boxes(const ChairParams& c) {
  for (const auto& [value, key] :
       {std::pair{c.seat_width_m, "seat_width_m"}, {c.seat_depth_m, "seat_depth_m"},
        {c.seat_height_m, "seat_height_m"}, {c.back_height_m, "back_height_m"},
        {c.board_m, "board_m"}})
    if (!(value > 0.0)) throw InputError("", 0, key, "must be positive");
  if (c.board_m * 3 > std::min(c.seat_width_m, c.seat_depth_m) || c.board_m >= c.seat_height_m)
    throw InputError("", 0, "board_m", "must be under a third of the seat and below its height");
  const double t = c.board_m, leg = c.seat_height_m - t;
  const double hx = (c.seat_depth_m - t) / 2, hy = (c.seat_width_m - t) / 2;
  std::vector<BoxPart> parts;
  for (const Vec2& corner : {Vec2(hx, hy), Vec2(hx, -hy), Vec2(-hx, -hy), Vec2(-hx, hy)})
    parts.push_back({Vec3(t, t, leg), make_pose(Vec3(corner.x(), corner.y(), leg / 2), 0.0)});
  parts.push_back({Vec3(c.seat_depth_m, c.seat_width_m, t),
                   make_pose(Vec3(0, 0, c.seat_height_m - t / 2), 0.0)});
  parts.push_back({Vec3(t, c.seat_width_m, c.back_height_m),
                   make_pose(Vec3(-hx, 0, c.seat_height_m + c.back_height_m / 2), 0.0)});
  return parts;
}

Mesh make_ngon_prism(const Vec2& centre, double radius, int sides, double z0, double z1,
                     double yaw_rad, double top_scale) {
  if (sides < 3 || sides > 256) throw InputError("", 0, "sides", "must be in [3, 256]");
  if (!(radius > 0.0)) throw InputError("", 0, "radius_m", "must be positive");
  std::vector<Vec2> poly;
  for (int i = 0; i < sides; ++i) {
    const double a = yaw_rad + 2.0 * M_PI * i / sides;
    poly.push_back(centre + radius * Vec2(std::cos(a), std::sin(a)));
  }
  return make_prism(poly, z0, z1, Pose::Identity(), top_scale);
}

std::vector<Mesh> make_wall(const std::vector<Vec2>& points, bool closed, double thickness,
                            double z0, double z1) {
  if (points.size() < 2) throw InputError("", 0, "points", "a wall needs at least 2 points");
  if (closed && points.size() < 3) throw InputError("", 0, "points", "a closed wall needs 3");
  if (!(thickness > 0.0)) throw InputError("", 0, "thickness_m", "must be positive");
  const std::size_t n = points.size();
  for (std::size_t i = 0; i + (closed ? 0 : 1) < n; ++i)
    if ((points[(i + 1) % n] - points[i]).norm() < 1e-6)
      throw InputError(
          "", 0, "points",
          "points " + std::to_string(i) + " and " + std::to_string((i + 1) % n) + " coincide");
  std::vector<Vec2> offset(n);
  for (std::size_t i = 0; i < n; ++i) offset[i] = mitre_offset(points, closed, i, thickness / 2);
  std::vector<Mesh> wall;
  for (std::size_t i = 0; i + (closed ? 0 : 1) < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const std::vector<Vec2> quad = {points[i] - offset[i], points[j] - offset[j],
                                    points[j] + offset[j], points[i] + offset[i]};
    if (!is_convex_ccw(quad))
      throw InputError(
          "", 0, "points",
          "segment " + std::to_string(i) + " is too short for the corners at its ends");
    wall.push_back(make_prism(quad, z0, z1));
  }
  return wall;
}

Mesh make_door(const Vec2& a, const Vec2& b, double wall_thickness, const DoorParams& door,
               double z0) {
  const double length = (b - a).norm();
  if (!(door.width_m > 0.0)) throw InputError("", 0, "width_m", "must be positive");
  if (!(door.height_m > 0.0)) throw InputError("", 0, "height_m", "must be positive");
  if (!(door.thickness_m > 0.0)) throw InputError("", 0, "thickness_m", "must be positive");
  if (!(door.at_m - door.width_m / 2 >= 0.0 && door.at_m + door.width_m / 2 <= length))
    throw InputError(
        "", 0, "at_m",
        "door must lie within its wall segment (length " + std::to_string(length) + " m)");
  const Vec2 d = (b - a) / length;
  const Vec2 n = left_normal(d) * (door.left_side ? 1.0 : -1.0);
  const Vec2 c = a + d * door.at_m;
  const double w = door.width_m / 2, y0 = wall_thickness / 2, y1 = y0 + door.thickness_m;
  return make_prism(
      {c - d * w + n * y0, c + d * w + n * y0, c + d * w + n * y1, c - d * w + n * y1}, z0,
      z0 + door.height_m);
}

bool is_closed(const Mesh& mesh) {
  // Weld by position so that uv seams (duplicated vertices) do not count as open edges.
  std::map<std::array<long long, 3>, int> ids;
  std::vector<int> weld(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    const std::array<long long, 3> key = {std::llround(v.x() * 1e5), std::llround(v.y() * 1e5),
                                          std::llround(v.z() * 1e5)};
    weld[i] = ids.emplace(key, int(ids.size())).first->second;
  }
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles) {
    const int v[3] = {weld[t[0]], weld[t[1]], weld[t[2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) return false;
    for (int e = 0; e < 3; ++e) ++directed[{v[e], v[(e + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    const auto back = directed.find({edge.second, edge.first});
    if (count != 1 || back == directed.end() || back->second != 1) return false;
  }
  return !mesh.triangles.empty();
}

double signed_volume(const Mesh& mesh) {
  double v = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
               c = mesh.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

void append_mesh(Mesh& mesh, const Mesh& part) {
  const bool with_uvs = mesh.uvs.size() == mesh.vertices.size() &&
                        part.uvs.size() == part.vertices.size() && !part.uvs.empty() &&
                        (mesh.vertices.empty() || !mesh.uvs.empty());
  const int base = int(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), part.vertices.begin(), part.vertices.end());
  for (const auto& t : part.triangles)
    mesh.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  if (with_uvs)
    mesh.uvs.insert(mesh.uvs.end(), part.uvs.begin(), part.uvs.end());
  else
    mesh.uvs.clear();
}

}  // namespace evg::sim
