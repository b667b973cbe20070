#pragma once
// Exact ground truth of a world on a grid.
#include <cstdint>

#include "evg/core/camera.hpp"
#include "evg/core/grid.hpp"
#include "evg/core/image.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/sim/world.hpp"

namespace evg::sim {

struct TruthGrid {
  DenseGrid<std::uint8_t> flags;   ///< TruthFlags per cell
  io::SparseColours albedo;        ///< true albedo of each occupied cell
};

/// Occupancy by exact triangle-box overlap, solid meshes' interiors filled, plus albedo.
TruthGrid voxelize(const World& world, const GridSpec& spec);

/// Marks cells seen from one camera: cells the rays cross up to their hit, and the hit cell.
/// `depth` is z-depth [m] (0 = no hit: the ray is traced to `max_range_m`).
void mark_observed(DenseGrid<std::uint8_t>& flags, const CameraModel& model,
                   const Pose& T_world_camera, const ImageF& depth, double max_range_m = 12.0);

}  // namespace evg::sim
