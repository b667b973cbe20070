#pragma once
// Exact ground truth of a world on a grid. The rules are written out in docs/truth.md.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "evg/core/camera.hpp"
#include "evg/core/grid.hpp"
#include "evg/core/grid_walk.hpp"
#include "evg/core/image.hpp"
#include "evg/core/progress.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/sim/triangle_box.hpp"
#include "evg/sim/world.hpp"

namespace evg::sim {

struct TruthParams {
  /// Vertex coordinates this close to a cell-face plane are moved onto it [cells]: the world
  /// is stored in float (0.6 um steps at 10 m), so a box meant to end at 0.30 m ends at
  /// 0.3000000119 m and would otherwise spill into one more layer of cells.
  double snap_tolerance_cells = 1e-4;
  /// Albedo quadrature: each level splits every sample triangle in four (3 * 4^level samples
  /// per triangle of a clipped surface piece).
  int albedo_subdivisions = 1;
  void validate() const;  ///< throws InputError (file "truth", key = the field)
};

struct TruthStats {
  std::size_t triangles = 0;             ///< non-degenerate triangles voxelised
  std::size_t surface_cells = 0;         ///< cells occupied by a surface
  std::size_t interior_cells = 0;        ///< cells occupied only as the inside of a solid
  std::vector<std::string> open_solids;  ///< meshes marked solid that are not closed: not filled
};

struct TruthGrid {
  DenseGrid<std::uint8_t> flags;  ///< TruthFlags per cell
  io::SparseColours albedo;       ///< true albedo of each occupied cell, sorted by cell
  TruthStats stats;
};

/// Occupancy by exact triangle-box overlap, solid meshes' interiors filled, plus albedo.
/// Parallel (TBB) and deterministic. Throws InputError for a mesh with a bad material or
/// vertex index, ShapeError never.
TruthGrid voxelize(const World& world, const GridSpec& spec);
TruthGrid voxelize(const World& world, const GridSpec& spec, const TruthParams& params,
                   const ProgressFn& progress = {});

/// Plain reference: every cell against every triangle, interiors by the generalised winding
/// number at cell centres. Small grids only (tests, benchmarks).
TruthGrid voxelize_reference(const World& world, const GridSpec& spec,
                             const TruthParams& params = {});

struct ObservedParams {
  double max_range_m = 12.0;  ///< rays with no hit (depth 0) are traced this far [m]
  /// Largest spacing between marking rays across the ray [cells]. 1/sqrt(2) guarantees that a
  /// ray passes through every cell whose inscribed ball lies in the view, in front of the
  /// surfaces (a square lattice of pitch h meets every disc of radius h/sqrt(2)).
  double ray_spacing_cells = 0.7071;
  /// The segment runs this far past the hit [cells], so that the hit cell behind a surface
  /// lying on a cell boundary (the cell the truth occupies) is counted.
  double hit_extension_cells = 0.01;
  void validate() const;  ///< throws InputError (file "observed", key = the field)
};

struct ObservedStats {
  std::size_t segments = 0;     ///< ray segments walked
  std::size_t cell_visits = 0;  ///< cells the segments crossed (with repeats)
};

/// Marks cells seen from one camera: cells the rays cross up to their hit, and the hit cell.
/// `depth` is z-depth [m] (0 = no hit: the ray is traced to `max_range_m`). Thread-safe
/// against other calls on the same flags (bits are set atomically); only kTruthObserved is
/// written. Throws ShapeError when the depth image does not match the camera, InputError for
/// a negative or non-finite depth (naming the pixel).
void mark_observed(DenseGrid<std::uint8_t>& flags, const CameraModel& model,
                   const Pose& T_world_camera, const ImageF& depth, double max_range_m = 12.0);
ObservedStats mark_observed(DenseGrid<std::uint8_t>& flags, const CameraModel& model,
                            const Pose& T_world_camera, const ImageF& depth,
                            const ObservedParams& params);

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
