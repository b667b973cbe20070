// octomap_peer_map: maps a data set's ground views twice from the same stereo ranges, with
// evgrid's evidence cones and with OctoMap's insertPointCloud of each feature's best range, and
// writes both grids for `evgrid score`. The peer stays out of the product (docs/results.md).
//   octomap_peer_map DATASET CALIBRATION|- OURS.evg PEER.evg
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "evg/evidence/sensor_model.hpp"
#include "evg/io/calibration_io.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/map/map_builder.hpp"
#include "octomap_insertion.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: octomap_peer_map DATASET CALIBRATION|- OURS.evg PEER.evg\n");
    return 2;
  }
  try {
    evg::io::Dataset dataset = evg::io::read_dataset(argv[1]);
    const std::string calibration = argv[2];
    if (calibration != "-")
      evg::io::apply_calibration(dataset, evg::io::read_calibration(calibration), calibration);
    const evg::mapper::SensorModel model;
    const evg::mapper::ViewRanger stereo = evg::mapper::stereo_view_ranger(dataset.rig, {});
    std::vector<evg::peers::PeerCloud> clouds;  // the peer gets the same best-range points
    const evg::mapper::ViewRanger ranger = [&](const evg::io::Dataset& d, std::size_t v) {
      evg::ViewRanges r = stereo(d, v);
      for (auto& c : evg::peers::peer_clouds(r, model.max_range_m)) clouds.push_back(std::move(c));
      return r;
    };
    evg::mapper::MapStats stats;
    const evg::DenseGrid<float> ours =
        evg::mapper::build_map(dataset, evg::mapper::ground_views(dataset), ranger, model,
                               evg::mapper::MapOptions(), {}, &stats);
    evg::io::write_grid(argv[3], ours);
    const evg::peers::PeerMap peer =
        evg::peers::octomap_peer_map(dataset.grid, clouds, model.max_range_m);
    evg::io::write_grid(argv[4], peer.grid);
    std::printf("evgrid evidence: %zu rays in %.2f s; OctoMap: %zu points inserted in %.2f s\n",
                stats.rays_added, stats.evidence_seconds, peer.points, peer.insert_seconds);
    std::printf("wrote %s and %s\n", argv[3], argv[4]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octomap_peer_map: %s\n", e.what());
    return 2;
  }
  return 0;
}
