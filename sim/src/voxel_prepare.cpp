// World -> grid-coordinate triangles, mesh closedness, and the albedo quadrature of a cell.
#include <algorithm>
#include <cmath>
#include <map>

#include "evg/core/error.hpp"
#include "evg/sim/truth.hpp"
#include "truth_detail.hpp"

namespace evg::sim {
namespace truth_detail {
namespace {

using Key = std::array<float, 3>;

Key key_of(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }

void check_mesh(const World& world, const Mesh& mesh) {
  if (mesh.material < 0 || std::size_t(mesh.material) >= world.materials.size())
    throw InputError("world", 0, "mesh '" + mesh.name + "' material",
                     "material index " + std::to_string(mesh.material) + " out of range");
  const int n = int(mesh.vertices.size());
  for (const auto& tri : mesh.triangles)
    for (int a = 0; a < 3; ++a)
      if (tri[a] < 0 || tri[a] >= n)
        throw InputError("world", 0, "mesh '" + mesh.name + "' triangles",
                         "vertex index " + std::to_string(tri[a]) + " out of range");
}

double snap(double x, double tolerance) {
  const double r = std::round(x);
  return std::abs(x - r) <= tolerance ? r : x;
}

Vec3 to_grid(const Eigen::Vector3f& p_world, const GridSpec& spec, double tolerance) {
  const Vec3 q = (p_world.cast<double>() - spec.origin) / spec.cell_size;
  return Vec3(snap(q.x(), tolerance), snap(q.y(), tolerance), snap(q.z(), tolerance));
}

// Area-weighted samples of one triangle of a clipped piece (grid coordinates).
struct Sampler {
  const World& world;
  const GridSpec& spec;
  const Mesh& mesh;
  const Material& material;
  const GridTriangle& tri;
  const Eigen::Vector3i& face;
  Vec3 normal_world;
  AlbedoSum& sum;

  Eigen::Vector2f uv_at(const Vec3& p) const {
    if (mesh.uvs.size() != mesh.vertices.size()) return Eigen::Vector2f::Zero();
    const Vec3 e0 = tri.v[1] - tri.v[0], e1 = tri.v[2] - tri.v[0], e2 = p - tri.v[0];
    const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1);
    const double d20 = e2.dot(e0), d21 = e2.dot(e1), denom = d00 * d11 - d01 * d01;
    const float bv = float((d11 * d20 - d01 * d21) / denom);
    const float bw = float((d00 * d21 - d01 * d20) / denom);
    return (1.0f - bv - bw) * mesh.uvs[face[0]] + bv * mesh.uvs[face[1]] + bw * mesh.uvs[face[2]];
  }
  void add(const Vec3& p_grid, double weight) {
    const Vec3 p_world = spec.origin + p_grid * spec.cell_size;
    const Vec3 c = surface_albedo(world, material, p_world, normal_world, uv_at(p_grid));
    sum.r += weight * c.x();
    sum.g += weight * c.y();
    sum.b += weight * c.z();
    sum.w += weight;
  }
  // Degree-2 three-point rule on each leaf of `level` midpoint subdivisions.
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c, int level) {
    if (level > 0) {
      const Vec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
      triangle(a, ab, ca, level - 1);
      triangle(ab, b, bc, level - 1);
      triangle(ca, bc, c, level - 1);
      triangle(ab, bc, ca, level - 1);
      return;
    }
    const double w = 0.5 * (b - a).cross(c - a).norm() / 3.0;
    if (!(w > 0)) return;
    add((4.0 * a + b + c) / 6.0, w);
    add((a + 4.0 * b + c) / 6.0, w);
    add((a + b + 4.0 * c) / 6.0, w);
  }
};

}  // namespace

bool mesh_is_closed(const Mesh& mesh) {
  // +1 for each use a->b with a < b, -1 for b->a: a closed, oriented mesh sums to 0 per edge.
  std::map<std::pair<Key, Key>, int> balance;
  for (const auto& tri : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const Key a = key_of(mesh.vertices[tri[e]]), b = key_of(mesh.vertices[tri[(e + 1) % 3]]);
      if (a == b) continue;
      if (a < b)
        ++balance[{a, b}];
      else
        --balance[{b, a}];
    }
  if (balance.empty()) return false;
  return std::all_of(balance.begin(), balance.end(), [](const auto& kv) { return kv.second == 0; });
}

PreparedWorld prepare_world(const World& world, const GridSpec& spec, const TruthParams& params) {
  spec.validate("truth grid");
  params.validate();
  PreparedWorld out;
  out.filled.assign(world.meshes.size(), 0);
  for (std::size_t m = 0; m < world.meshes.size(); ++m) {
    const Mesh& mesh = world.meshes[m];
    check_mesh(world, mesh);
    if (mesh.solid) {
      out.filled[m] = mesh_is_closed(mesh);
      if (!out.filled[m]) out.open_solids.push_back(mesh.name);
    }
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      const auto& tri = mesh.triangles[f];
      const GridTriangle t = GridTriangle::from_vertices(
          to_grid(mesh.vertices[tri[0]], spec, params.snap_tolerance_cells),
          to_grid(mesh.vertices[tri[1]], spec, params.snap_tolerance_cells),
          to_grid(mesh.vertices[tri[2]], spec, params.snap_tolerance_cells));
      if (t.degenerate()) continue;
      out.triangles.push_back(t);
      out.mesh_of.push_back(int(m));
      out.face_of.push_back(int(f));
    }
  }
  return out;
}

void accumulate_albedo(const World& world, const GridSpec& spec, const PreparedWorld& prepared,
                       std::size_t tri, const CellIndex& c, int subdivisions, AlbedoSum& sum) {
  const GridTriangle& t = prepared.triangles[tri];
  const Mesh& mesh = world.meshes[prepared.mesh_of[tri]];
  Sampler sampler{world,
                  spec,
                  mesh,
                  world.materials[mesh.material],
                  t,
                  mesh.triangles[prepared.face_of[tri]],
                  t.normal.normalized(),
                  sum};
  const Vec3 lo = c.cast<double>();
  const ClipPolygon piece = clip_to_box(t, lo, lo + Vec3::Ones());
  const double before = sum.w;
  for (int i = 1; i + 1 < piece.n; ++i)
    sampler.triangle(piece.p[0], piece.p[i], piece.p[i + 1], subdivisions);
  if (sum.w > before) return;
  // A contact of zero area (an edge or corner on the cell): one sample with a weight that
  // any piece of real area outweighs.
  Vec3 p = t.centroid;
  if (piece.n > 0) {
    p.setZero();
    for (int i = 0; i < piece.n; ++i) p += piece.p[i];
    p /= piece.n;
  }
  sampler.add(p, 1e-12);
}

std::array<std::uint8_t, 3> to_rgb8(const Vec3& linear) {
  std::array<std::uint8_t, 3> rgb;
  for (int a = 0; a < 3; ++a)
    rgb[a] = std::uint8_t(std::lround(std::clamp(linear[a], 0.0, 1.0) * 255.0));
  return rgb;
}

std::array<std::uint8_t, 3> cell_rgb(const AlbedoSum& sum) {
  if (!(sum.w > 0)) return {0, 0, 0};
  return to_rgb8(Vec3(sum.r, sum.g, sum.b) / sum.w);
}

}  // namespace truth_detail

void TruthParams::validate() const {
  if (!(snap_tolerance_cells >= 0 && snap_tolerance_cells < 0.01))
    throw InputError("truth", 0, "snap_tolerance_cells", "must be in [0, 0.01)");
  if (albedo_subdivisions < 0 || albedo_subdivisions > 4)
    throw InputError("truth", 0, "albedo_subdivisions", "must be in 0..4");
}

}  // namespace evg::sim
