// The OctoMap peer, side by side with the evidence back end on the same rays: one view of
// 10,000 features, best range per feature inserted with OcTree::insertPointCloud from the
// same origins, against add_view_evidence's whole cones (BM_AddViewEvidence in
// evidence_bench.cpp uses the same generator and seed).
#include <benchmark/benchmark.h>

#include <random>

#include "evg/map/map_builder.hpp"
#include "octomap_insertion.hpp"

namespace evg::mapper {
namespace {

// Rays from three camera centres of a knee-height rig to surfaces 0.5 .. 5 m away.
ViewRanges peer_view(unsigned seed, int features) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  ViewRanges v;
  for (int n = 0; n < features; ++n) {
    RangedFeature f;
    f.camera = n % 3;
    f.origin_world = Vec3(2.0, 5.0 + 0.06 * (f.camera - 1), 0.5 + 0.03 * (f.camera == 2));
    f.direction_world = Vec3(1.0, 0.55 * u(rng), 0.4 * u(rng)).normalized();
    const float range = float(0.5 + 4.5 * u01(rng));
    f.ranges = {range - 0.02f, range, range + 0.02f};
    f.costs = {30.0f, 3.0f, 30.0f};
    f.best = 1;
    v.features.push_back(std::move(f));
  }
  return v;
}

void BM_PeerOctomapInsert(benchmark::State& state) {
  const ViewRanges view = peer_view(3, 10000);
  const auto clouds = peers::peer_clouds(view, 8.0);
  for (auto _ : state)
    benchmark::DoNotOptimize(peers::octomap_peer_map(GridSpec(), clouds, 8.0).points);
  state.counters["rays/s"] = benchmark::Counter(double(state.iterations() * view.features.size()),
                                                benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PeerOctomapInsert)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PeerEvidenceSameRays(benchmark::State& state) {
  const ViewRanges view = peer_view(3, 10000);
  const Rig rig = make_equilateral_rig(EquilateralRigParams());
  for (auto _ : state) {
    DenseGrid<float> grid(GridSpec(), 0.0f);  // the peer also starts empty and fills a grid
    benchmark::DoNotOptimize(add_view_evidence(grid, view, rig, SensorModel(), MapOptions()));
  }
  state.counters["rays/s"] = benchmark::Counter(double(state.iterations() * view.features.size()),
                                                benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PeerEvidenceSameRays)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace evg::mapper
