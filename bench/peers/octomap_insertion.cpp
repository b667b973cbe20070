#include "octomap_insertion.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace evg::peers {
namespace {

octomap::point3d to_octomap(const Vec3& p) {
  return octomap::point3d(float(p.x()), float(p.y()), float(p.z()));
}

// Writes every leaf's log-odds into the cells its cube covers.
void rasterise_tree(const octomap::OcTree& tree, DenseGrid<float>& grid) {
  const GridSpec& spec = grid.spec();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double half = 0.5 * it.getSize();
    const Vec3 centre(it.getX(), it.getY(), it.getZ());
    const CellIndex lo = spec.cell_of(centre - Vec3::Constant(half - 0.25 * spec.cell_size));
    const CellIndex hi = spec.cell_of(centre + Vec3::Constant(half - 0.25 * spec.cell_size));
    const float value = it->getLogOdds();
    for (int k = std::max(0, lo.z()); k <= std::min(hi.z(), spec.dims.z() - 1); ++k)
      for (int j = std::max(0, lo.y()); j <= std::min(hi.y(), spec.dims.y() - 1); ++j)
        for (int i = std::max(0, lo.x()); i <= std::min(hi.x(), spec.dims.x() - 1); ++i)
          grid.at(CellIndex(i, j, k)) = value;
  }
}

}  // namespace

std::vector<PeerCloud> peer_clouds(const ViewRanges& view, double max_range_m) {
  std::vector<PeerCloud> clouds;
  for (const RangedFeature& f : view.features) {
    if (f.best < 0 || !(f.best_range() > 0) || f.best_range() > max_range_m) continue;
    auto it = std::find_if(clouds.begin(), clouds.end(),
                           [&](const PeerCloud& c) { return c.origin_world == f.origin_world; });
    if (it == clouds.end()) it = clouds.insert(clouds.end(), PeerCloud{f.origin_world, {}});
    it->points_world.push_back(f.origin_world + f.direction_world.normalized() * f.best_range());
  }
  return clouds;
}

PeerMap octomap_peer_map(const GridSpec& spec, const std::vector<PeerCloud>& clouds,
                         double max_range_m) {
  octomap::OcTree tree(spec.cell_size);
  PeerMap out;
  const auto start = std::chrono::steady_clock::now();
  for (const PeerCloud& c : clouds) {
    octomap::Pointcloud cloud;
    cloud.reserve(c.points_world.size());
    for (const Vec3& p : c.points_world) cloud.push_back(to_octomap(p));
    tree.insertPointCloud(cloud, to_octomap(c.origin_world), max_range_m);
    out.points += c.points_world.size();
  }
  out.insert_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.grid = DenseGrid<float>(spec, 0.0f);
  rasterise_tree(tree, out.grid);
  return out;
}

}  // namespace evg::peers
