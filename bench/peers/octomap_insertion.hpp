#pragma once
// The OctoMap peer: the same range points the evidence mapper uses (best range per feature,
// from the same ray origins) inserted into an octomap::OcTree at the grid's resolution with
// insertPointCloud, then converted to a dense log-odds grid the metrics score like ours.
#include <cstddef>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/match_curve.hpp"

namespace evg::peers {

/// Best-range points of one view, grouped by ray origin (one cloud per interest camera).
struct PeerCloud {
  Vec3 origin_world{0, 0, 0};
  std::vector<Vec3> points_world;
};

/// The clouds of a view: features with a valid best range no farther than max_range_m.
[[nodiscard]] std::vector<PeerCloud> peer_clouds(const ViewRanges& view, double max_range_m);

struct PeerMap {
  DenseGrid<float> grid;      ///< OctoMap's log-odds per cell (0 where it knows nothing)
  double insert_seconds = 0;  ///< wall time of insertPointCloud over all clouds [s]
  std::size_t points = 0;
};

/// Inserts the clouds in order (max range max_range_m) into an OcTree of the grid's cell size
/// and converts it to a dense grid of `spec`.
[[nodiscard]] PeerMap octomap_peer_map(const GridSpec& spec, const std::vector<PeerCloud>& clouds,
                                       double max_range_m);

}  // namespace evg::peers
