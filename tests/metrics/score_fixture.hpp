#pragma once
// Small grids with known scores, and a minimal data set on disk holding one of them as truth.
#include <filesystem>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/rig.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/grid_io.hpp"

namespace evg::metrics::test {

/// 20 x 16 x 12 cells of 5 cm, origin (0, 0, -0.05): layer k has its centre at
/// 0.05 k - 0.025 m, so with floor_z = 0 layer 0 lies under the floor.
inline GridSpec small_spec() {
  GridSpec s;
  s.dims = CellIndex(20, 16, 12);
  s.cell_size = 0.05;
  s.origin = Vec3(0, 0, -0.05);
  return s;
}

/// Truth: a wall filling the plane i = 10 (every j, k), everything observed.
inline DenseGrid<std::uint8_t> wall_truth(const GridSpec& s = small_spec(), int wall_i = 10) {
  DenseGrid<std::uint8_t> t(s, kTruthObserved);
  for (int k = 0; k < s.dims.z(); ++k)
    for (int j = 0; j < s.dims.y(); ++j) t.at(CellIndex(wall_i, j, k)) |= kTruthOccupied;
  return t;
}

/// Evidence that says exactly the truth: +2 on occupied cells, -2 elsewhere.
inline DenseGrid<float> evidence_of(const DenseGrid<std::uint8_t>& truth) {
  DenseGrid<float> e(truth.spec(), -2.0f);
  for (std::size_t n = 0; n < truth.size(); ++n)
    if (truth[n] & kTruthOccupied) e[n] = 2.0f;
  return e;
}

/// Writes DIR/dataset.json and DIR/truth/{truth.json, occupancy.evg[, albedo.evc]}, with one
/// ground view (no images) per rig height [m above floor_z].
inline void write_small_dataset(const std::string& dir, const DenseGrid<std::uint8_t>& truth,
                                const io::SparseColours* albedo = nullptr, double floor_z = 0.0,
                                const std::vector<double>& rig_heights_m = {}) {
  std::filesystem::create_directories(dir + "/truth");
  io::Dataset d;
  d.name = "metrics-test";
  d.grid = truth.spec();
  d.floor_z = floor_z;
  d.rig = make_equilateral_rig({});
  for (double h : rig_heights_m) {
    io::ViewRecord v;
    v.id = "v" + std::to_string(d.views.size());
    v.stop = int(d.views.size());
    v.T_world_rig.translation() = Vec3(0.5, 0.4, floor_z + h);
    v.plain.assign(d.rig.size(), "plain/" + v.id + ".png");
    d.views.push_back(v);
  }
  io::write_dataset(dir, d);
  io::DatasetTruth t;
  t.rig = d.rig;
  t.cameras.resize(d.rig.size());
  t.occupancy = "truth/occupancy.evg";
  io::write_grid(dir + "/" + t.occupancy, truth);
  if (albedo) {
    t.albedo = "truth/albedo.evc";
    io::write_colours(dir + "/" + t.albedo, *albedo);
  }
  io::write_truth(dir, t);
}

}  // namespace evg::metrics::test
