// Truth throughput: the fast voxeliser against the plain reference on one small scene (same
// run), the full 512 x 512 x 128 truth of the default hallway, and mark_observed() on rendered
// hallway depth images (fast pyramid against one ray per pixel).
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "evg/core/rig.hpp"
#include "evg/sim/render.hpp"
#include "evg/sim/scene.hpp"
#include "evg/sim/traverse.hpp"
#include "evg/sim/truth.hpp"
#include "truth_detail.hpp"

namespace {

using evg::Vec3;
using namespace evg::sim;

const Scene& hallway() {
  static const Scene s = load_scene(std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene");
  return s;
}

// The small scene: the hallway's triangles that fall in a 0.96 m cube around a door edge,
// on a 48^3 grid of 2 cm cells.
evg::GridSpec small_grid() {
  evg::GridSpec g;
  g.dims = evg::CellIndex(48, 48, 48);
  g.cell_size = 0.02;
  g.origin = Vec3(4.4, 2.0, 0.0);
  return g;
}

void BM_VoxelizeSmallFast(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(voxelize(hallway().world, small_grid()));
  state.SetItemsProcessed(state.iterations() * std::int64_t(small_grid().cell_count()));
}
BENCHMARK(BM_VoxelizeSmallFast)->Unit(benchmark::kMillisecond);

// A 16^3 corner of the same box: the reference is quadratic (cells x triangles).
void BM_VoxelizeSmallReference(benchmark::State& state) {
  evg::GridSpec g = small_grid();
  g.dims = evg::CellIndex(16, 16, 16);
  for (auto _ : state) benchmark::DoNotOptimize(voxelize_reference(hallway().world, g));
  state.SetItemsProcessed(state.iterations() * std::int64_t(g.cell_count()));
}
BENCHMARK(BM_VoxelizeSmallReference)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_VoxelizeSmallFast16(benchmark::State& state) {
  evg::GridSpec g = small_grid();
  g.dims = evg::CellIndex(16, 16, 16);
  for (auto _ : state) benchmark::DoNotOptimize(voxelize(hallway().world, g));
  state.SetItemsProcessed(state.iterations() * std::int64_t(g.cell_count()));
}
BENCHMARK(BM_VoxelizeSmallFast16)->Unit(benchmark::kMillisecond);

void BM_VoxelizeHallwayFull(benchmark::State& state) {
  TruthParams params;
  params.albedo_subdivisions = int(state.range(0));
  std::size_t occupied = 0;
  for (auto _ : state) {
    TruthGrid t = voxelize(hallway().world, hallway().grid, params);
    occupied = t.albedo.cells.size();
    benchmark::DoNotOptimize(t.flags.data());
  }
  state.counters["occupied"] = double(occupied);
  state.counters["triangles"] = double(hallway().world.triangle_count());
}
BENCHMARK(BM_VoxelizeHallwayFull)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->MeasureProcessCPUTime();

struct DepthViews {
  evg::CameraModel model;
  std::vector<evg::Pose> T_world_camera;
  std::vector<evg::ImageF> depth;
};

// One camera of the rig at the first two stops' four headings: 8 images of 640 x 480.
const DepthViews& depth_views() {
  static const DepthViews views = [] {
    DepthViews v;
    const Scene& s = hallway();
    const evg::Rig rig = evg::make_equilateral_rig(s.rig);
    v.model = rig.cameras.at(0).model;
    const Renderer renderer(s.world);
    const auto plan = plan_views(s.traverse, s.floor_z, {});
    for (std::size_t i = 0; i < 8 && i < plan.size(); ++i) {
      const evg::Pose T = plan[i].T_world_rig * rig.cameras.at(0).T_rig_camera;
      v.T_world_camera.push_back(T);
      v.depth.push_back(renderer.render_linear(v.model, T, std::nullopt, s.projector).depth);
    }
    return v;
  }();
  return views;
}

template <bool kReference>
void BM_MarkObserved(benchmark::State& state) {
  const DepthViews& v = depth_views();
  evg::DenseGrid<std::uint8_t> flags(hallway().grid, 0);
  ObservedStats stats;
  for (auto _ : state)
    for (std::size_t i = 0; i < v.depth.size(); ++i) {
      const ObservedStats s =
          kReference
              ? mark_observed_reference(flags, v.model, v.T_world_camera[i], v.depth[i],
                                        ObservedParams{})
              : mark_observed(flags, v.model, v.T_world_camera[i], v.depth[i], ObservedParams{});
      stats.cell_visits += s.cell_visits;
      stats.segments += s.segments;
    }
  state.SetItemsProcessed(state.iterations() * std::int64_t(v.depth.size()));  // images
  state.counters["visits/image"] =
      double(stats.cell_visits) / double(state.iterations() * v.depth.size());
  state.counters["segments/image"] =
      double(stats.segments) / double(state.iterations() * v.depth.size());
  std::size_t observed = 0;
  for (std::size_t n = 0; n < flags.size(); ++n) observed += (flags[n] & evg::kTruthObserved) != 0;
  state.counters["observed"] = double(observed);
}
BENCHMARK_TEMPLATE(BM_MarkObserved, false)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_TEMPLATE(BM_MarkObserved, true)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
