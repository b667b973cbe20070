// Evidence back end: cones per second (fast kernel vs the plain reference, side by side) and
// one whole view of 10,000 rays through add_view_evidence on a full 512 x 512 x 128 grid
// (whole maps per view, one pass or two: whole_view_bench.cpp).
#include <benchmark/benchmark.h>

#include <random>

#include "evg/evidence/evidence.hpp"
#include "evg/evidence/probability.hpp"
#include "evg/map/map_builder.hpp"
#include "evidence_reference.hpp"

namespace evg::mapper {
namespace {

GridSpec full_grid() { return GridSpec(); }  // 512 x 512 x 128, 2 cm

std::vector<float> hypotheses() {
  std::vector<float> r{0.3f};
  while (r.back() < 8.0f) r.push_back(r.back() + std::max(0.02f, r.back() * r.back() / 66.5f));
  return r;
}

// A hallway-like view: rays from a knee-height camera to surfaces 0.5 .. 5 m away; one in
// ten with a second, competing dip.
ViewRanges synthetic_view(unsigned seed, int features) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0), chance(100.0, 400.0);
  const std::vector<float> r = hypotheses();
  ViewRanges v;
  for (int n = 0; n < features; ++n) {
    RangedFeature f;
    f.camera = n % 3;
    f.origin_world = Vec3(2.0, 5.0, 0.5);
    f.direction_world = Vec3(1.0, 0.55 * u(rng), 0.4 * u(rng)).normalized();
    const double range = 0.5 + 4.5 * u01(rng);
    f.ranges = r;
    for (std::size_t k = 0; k < r.size(); ++k) f.costs.push_back(float(chance(rng)));
    const std::size_t k = std::lower_bound(r.begin(), r.end(), float(range)) - r.begin();
    f.costs[k] = 3.0f;
    f.costs[k - 1] = f.costs[k + 1] = 30.0f;
    if (u01(rng) < 0.1) f.costs[std::size_t(u01(rng) * k)] = 3.5f;
    f.best = int(k);
    v.features.push_back(std::move(f));
  }
  return v;
}

std::vector<EvidenceRay> rays_of(const ViewRanges& v, const SensorModel& m) {
  std::vector<EvidenceRay> rays;
  for (const auto& f : v.features)
    rays.push_back(make_evidence_ray(f, evidence_probabilities(f, m), RayGeometry{554.0, 0.12}, m));
  return rays;
}

template <bool kFast>
void BM_RasteriseCone(benchmark::State& state) {
  const SensorModel m;
  const auto rays = rays_of(synthetic_view(1, 512), m);
  const GridSpec spec = full_grid();
  std::vector<CellEvidence> out;
  std::size_t i = 0, cells = 0;
  for (auto _ : state) {
    out.clear();
    if (kFast)
      rasterise_cone(rays[i++ % rays.size()], m, spec, out);
    else
      rasterise_cone_reference(rays[i++ % rays.size()], m, spec, out);
    cells += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["cones/s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cells/cone"] = double(cells) / double(state.iterations());
}
BENCHMARK_TEMPLATE(BM_RasteriseCone, true)->Name("BM_RasteriseCone/fast");
BENCHMARK_TEMPLATE(BM_RasteriseCone, false)->Name("BM_RasteriseCone/reference");

void BM_AddViewEvidence(benchmark::State& state) {
  const SensorModel m;
  const ViewRanges view = synthetic_view(2, 10000);
  const Rig rig = make_equilateral_rig(EquilateralRigParams());
  DenseGrid<float> grid(full_grid(), 0.0f);
  MapOptions o;
  o.prior_probe = state.range(0) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(add_view_evidence(grid, view, rig, m, o));
  state.counters["rays/s"] = benchmark::Counter(double(state.iterations() * view.features.size()),
                                                benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AddViewEvidence)
    ->ArgName("prior_probe")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace evg::mapper
