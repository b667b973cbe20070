// The plain reference voxeliser: every cell against every triangle; interiors by the
// generalised winding number (solid angles, Van Oosterom-Strackee) at the cell centre, which
// shares nothing with the fast path's column crossings.
#include <cmath>

#include "evg/sim/truth.hpp"
#include "truth_detail.hpp"

namespace evg::sim {
namespace {

using namespace truth_detail;

// Solid angle of a triangle seen from p, signed by orientation [sr].
double solid_angle(const GridTriangle& t, const Vec3& p) {
  const Vec3 a = t.v[0] - p, b = t.v[1] - p, c = t.v[2] - p;
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double numerator = a.dot(b.cross(c));
  const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
  return 2.0 * std::atan2(numerator, denominator);
}

// Lowest-index filled mesh whose winding number at p exceeds 1/2, or -1.
int containing_mesh(const PreparedWorld& prepared, std::size_t mesh_count, const Vec3& p) {
  std::vector<double> angle(mesh_count, 0.0);
  for (std::size_t t = 0; t < prepared.triangles.size(); ++t)
    if (prepared.filled[prepared.mesh_of[t]])
      angle[prepared.mesh_of[t]] += solid_angle(prepared.triangles[t], p);
  for (std::size_t m = 0; m < mesh_count; ++m)
    if (std::abs(angle[m]) > 2.0 * M_PI) return int(m);
  return -1;
}

}  // namespace

TruthGrid voxelize_reference(const World& world, const GridSpec& spec, const TruthParams& params) {
  const PreparedWorld prepared = prepare_world(world, spec, params);
  TruthGrid out;
  out.flags = DenseGrid<std::uint8_t>(spec, 0);
  out.albedo.spec = spec;
  for (std::size_t n = 0; n < spec.cell_count(); ++n) {
    const CellIndex c = spec.cell_of_linear(n);
    AlbedoSum sum;
    for (std::size_t t = 0; t < prepared.triangles.size(); ++t)
      if (triangle_occupies_cell(prepared.triangles[t], c))
        accumulate_albedo(world, spec, prepared, t, c, params.albedo_subdivisions, sum);
    std::array<std::uint8_t, 3> rgb;
    if (sum.w > 0) {
      rgb = cell_rgb(sum);
      ++out.stats.surface_cells;
    } else {
      const int mesh =
          containing_mesh(prepared, world.meshes.size(), c.cast<double>() + Vec3::Constant(0.5));
      if (mesh < 0) continue;
      rgb = to_rgb8(world.materials[world.meshes[mesh].material].colour);
      ++out.stats.interior_cells;
    }
    out.flags[n] |= kTruthOccupied;
    out.albedo.cells.push_back(std::uint32_t(n));
    out.albedo.rgb.push_back(rgb);
  }
  out.stats.triangles = prepared.triangles.size();
  out.stats.open_solids = prepared.open_solids;
  return out;
}

}  // namespace evg::sim
