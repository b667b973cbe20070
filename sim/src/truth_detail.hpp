#pragma once
// Private to evg::sim: the plain reference voxeliser and observed-cell marker that tests and
// benchmarks hold the fast ones to, and the pieces both share.
#include "evg/sim/truth.hpp"

namespace evg::sim {

/// Plain reference: every cell against every triangle, interiors by the generalised winding
/// number at cell centres. Small grids only (tests, benchmarks).
TruthGrid voxelize_reference(const World& world, const GridSpec& spec,
                             const TruthParams& params = {});

/// Plain reference: one ray per pixel through the pixel centre, walked whole.
ObservedStats mark_observed_reference(DenseGrid<std::uint8_t>& flags, const CameraModel& model,
                                      const Pose& T_world_camera, const ImageF& depth,
                                      const ObservedParams& params);

/// Shared by the fast and the reference voxelisers; not an interface for other modules.
namespace truth_detail {

struct PreparedWorld {
  std::vector<GridTriangle> triangles;  ///< non-degenerate triangles, grid coordinates
  std::vector<int> mesh_of;             ///< per triangle: index into World::meshes
  std::vector<int> face_of;             ///< per triangle: index into Mesh::triangles
  std::vector<char> filled;             ///< per mesh: solid and closed, interior filled
  std::vector<std::string> open_solids;
};

PreparedWorld prepare_world(const World& world, const GridSpec& spec, const TruthParams& params);

/// Closed and consistently oriented: every edge (by vertex position) is used once in each
/// direction.
[[nodiscard]] bool mesh_is_closed(const Mesh& mesh);

struct AlbedoSum {
  double r = 0, g = 0, b = 0, w = 0;
};

/// Adds the area-weighted albedo samples of triangle `tri` inside cell `c` to `sum`.
void accumulate_albedo(const World& world, const GridSpec& spec, const PreparedWorld& prepared,
                       std::size_t tri, const CellIndex& c, int subdivisions, AlbedoSum& sum);

[[nodiscard]] std::array<std::uint8_t, 3> to_rgb8(const Vec3& linear);

/// Colour of a cell from its albedo sum (black when nothing was sampled).
[[nodiscard]] std::array<std::uint8_t, 3> cell_rgb(const AlbedoSum& sum);

/// Cells [k_begin, k_end) of one column whose centres lie inside the solids.
struct InteriorRun {
  int k_begin = 0;
  int k_end = 0;
  int mesh = -1;  ///< the solid whose surface opens the run, seen from below
};

struct Interior {
  std::vector<InteriorRun> runs;     ///< by column, then k
  std::vector<std::uint32_t> first;  ///< column i + nx j owns runs [first[c], first[c + 1])
};

/// Interior runs of the filled meshes by winding number along each column through the cell
/// centres (parallel, deterministic).
[[nodiscard]] Interior find_interior(const PreparedWorld& prepared, const GridSpec& spec);

/// The run's mesh for cell k of a column, or -1 outside every solid.
[[nodiscard]] int interior_mesh(const Interior& interior, std::size_t column, int k);

/// evg::walk_segment() with the same arithmetic, so the same cells in the same order, but a
/// branch-free choice of the next axis and a running linear index: the observed mask's inner
/// loop, where walk_segment's unpredictable axis branch costs most of the time. Calls
/// visit(linear_index) for each cell; returns the number of cells.
template <class Visit>
int walk_segment_linear(const GridSpec& spec, const Vec3& from, const Vec3& to, Visit&& visit) {
  WalkStart w;
  if (!start_walk(spec, from, to, w)) return 0;
  const double t1 = w.t1;
  const CellIndex c = w.cell;
  const int* step = w.step;
  const double* t_max = w.t_max;
  const double* t_delta = w.t_delta;
  const std::ptrdiff_t stride[3] = {1, spec.dims.x(),
                                    std::ptrdiff_t(spec.dims.x()) * spec.dims.y()};
  std::ptrdiff_t jump[3];
  for (int a = 0; a < 3; ++a) jump[a] = step[a] * stride[a];
  // Everything the loop touches lives in registers: the axis choice is selects, not branches.
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  int cx = c.x(), cy = c.y(), cz = c.z();
  const unsigned nx = unsigned(spec.dims.x()), ny = unsigned(spec.dims.y()),
                 nz = unsigned(spec.dims.z());
  std::ptrdiff_t n = std::ptrdiff_t(spec.linear(c));
  int visited = 0;
  while (true) {
    ++visited;
    visit(std::size_t(n));
    const bool x_first = tx < ty;  // walk_segment's order, ties included
    const double m = x_first ? tx : ty;
    const bool z_next = !(m < tz);
    if ((z_next ? tz : m) >= t1) break;
    const bool ax = !z_next && x_first, ay = !z_next && !x_first;
    cx += ax ? step[0] : 0;
    cy += ay ? step[1] : 0;
    cz += z_next ? step[2] : 0;
    if ((unsigned(cx) >= nx) | (unsigned(cy) >= ny) | (unsigned(cz) >= nz)) break;
    n += ax ? jump[0] : (ay ? jump[1] : jump[2]);
    tx += ax ? t_delta[0] : 0.0;
    ty += ay ? t_delta[1] : 0.0;
    tz += z_next ? t_delta[2] : 0.0;
  }
  return visited;
}

}  // namespace truth_detail
}  // namespace evg::sim
