#pragma once
// Exports of an evidence grid, classified by the Two Thresholds: occupied cells as a coloured
// PLY point cloud (MeshLab, Open3D, CloudCompare), an OctoMap .bt file (octovis, RViz, MoveIt)
// and a plan-view PNG. All writes are atomic.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "evg/core/grid.hpp"
#include "evg/core/image.hpp"
#include "evg/io/grid_io.hpp"

namespace evg::mapper {

struct ExportOptions {
  Thresholds thresholds;         ///< cell classes
  double floor_z = 0.0;          ///< height colours start here [m]
  double colour_height_m = 2.0;  ///< height colours span floor_z .. floor_z + this [m]
  bool bt_free_cells = true;     ///< also store empty cells as free in the .bt file
  void validate() const;
};

/// "DIR/map.evg" -> "DIR/map.colour.evc" (one rule, in evg::io).
using io::colour_companion_path;

/// Height-coded colour (blue at the floor through green to red at the top of the span).
[[nodiscard]] std::array<std::uint8_t, 3> height_colour(double z, const ExportOptions& options);

/// Binary little-endian PLY of the occupied cells' centres, coloured from `colours` where it
/// holds the cell (it must have the grid's spec: else evg::ShapeError), else by height.
/// Returns the number of points written.
std::size_t write_ply(const std::string& path, const DenseGrid<float>& grid,
                      const io::SparseColours* colours, const ExportOptions& options);

/// OctoMap OcTree at the grid's resolution: occupied cells with their log-odds, empty ones as
/// free (option). Cell centres fall on OctoMap voxel centres when the grid origin is a multiple
/// of the cell size. Returns the number of occupied cells written.
std::size_t write_octomap_bt(const std::string& path, const DenseGrid<float>& grid,
                             const ExportOptions& options);

/// Plan view, one pixel per column (x right, y up), by the rule of `evgrid render --plan`: the
/// height colour of the top cell of the column's largest occupied cluster (evg::largest_cluster);
/// else, if any cell of the column is empty, kPlanEmpty; else kPlanUnknown.
inline constexpr std::array<std::uint8_t, 3> kPlanEmpty{235, 235, 235};
inline constexpr std::array<std::uint8_t, 3> kPlanUnknown{48, 48, 56};
[[nodiscard]] ImageU8 plan_view_classes(const DenseGrid<float>& grid, const ExportOptions& options);
void write_plan_png(const std::string& path, const DenseGrid<float>& grid,
                    const ExportOptions& options);

}  // namespace evg::mapper
