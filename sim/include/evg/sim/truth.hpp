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

}  // namespace evg::sim
