// One whole view, stereo and evidence (issue 5.9): a synthetic 640x480 trinocular corridor
// with 10,000 features (as stereo_bench.cpp), raw images in; ranging, curve -> probability,
// cones added to a full 512 x 512 x 128 grid of 2 cm cells. Both cores (TBB, wall time), and
// one thread (the work); evidence alone on the same ranged view, for the split and the
// evidence cones added per second.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <memory>

#include "evg/map/map_builder.hpp"
#include "evg/stereo/stereo.hpp"
#include "evg/testing/stereo_synthetic.hpp"

namespace {

using namespace evg;
using namespace evg::mapper;

struct WholeView {
  evg::Rig rig = evg::make_equilateral_rig(evg::EquilateralRigParams{});
  StereoParams params;
  SensorModel model;
  SyntheticShot shot;
  std::unique_ptr<StereoRanger> ranger;
  ViewRanges ranged;
  evg::GridSpec spec;  // 512 x 512 x 128, 2 cm: the corridor (x 0..6 m, |y| < 1.1 m) inside

  WholeView() {
    SyntheticScene scene = SyntheticScene::corridor(-0.4, 6.0, 1.1);
    for (auto& plane : scene.planes) plane.texture_cell_m = 0.004;  // enough maxima for 10,000
    shot = render_synthetic(scene, rig, evg::Pose::Identity());
    ranger = std::make_unique<StereoRanger>(rig, params);
    ranged = ranger->range_images(shot.images, evg::Pose::Identity(), "v");
    spec.origin = evg::Vec3(-1.0, -5.12, -1.28);
  }
  static const WholeView& get() {
    static const WholeView v;
    return v;
  }
};

void set_counters(benchmark::State& state, const MapStats& last, std::size_t features) {
  state.counters["features"] = double(features);
  state.counters["cones"] = double(last.rays_added);
  state.counters["cones/s"] =
      benchmark::Counter(double(last.rays_added * state.iterations()), benchmark::Counter::kIsRate);
}

// Raw images to evidence in the grid, on as many threads as TBB is allowed.
void run_whole_view(benchmark::State& state) {
  const WholeView& w = WholeView::get();
  evg::DenseGrid<float> grid(w.spec, 0.0f);
  MapStats last;
  std::size_t features = 0;
  for (auto _ : state) {
    const ViewRanges view = w.ranger->range_images(w.shot.images, evg::Pose::Identity(), "v");
    last = add_view_evidence(grid, view, w.rig, w.model, MapOptions{});
    features = view.features.size();
  }
  set_counters(state, last, features);
}

// The figure: both cores, wall time.
void BM_WholeViewStereoAndEvidence(benchmark::State& state) { run_whole_view(state); }
BENCHMARK(BM_WholeViewStereoAndEvidence)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WholeViewStereoAndEvidenceOneThread(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  run_whole_view(state);
}
BENCHMARK(BM_WholeViewStereoAndEvidenceOneThread)->Unit(benchmark::kMillisecond);

// Evidence alone for the same ranged view (curve -> probability -> cones -> grid), both
// cores; the argument switches Prior Probe.
void BM_WholeViewEvidence(benchmark::State& state) {
  const WholeView& w = WholeView::get();
  evg::DenseGrid<float> grid(w.spec, 0.0f);
  MapOptions options;
  options.prior_probe = state.range(0) != 0;
  MapStats last;
  for (auto _ : state) last = add_view_evidence(grid, w.ranged, w.rig, w.model, options);
  set_counters(state, last, w.ranged.features.size());
}
BENCHMARK(BM_WholeViewEvidence)
    ->ArgName("prior_probe")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The map's evidence per view as `evgrid map` adds it by default: 32 copies of the ranged
// view through build_map_from_ranges into fresh full-size grids, one pass or two (the
// consistency pass: rays kept, checked against the first grid, added again, contested cells).
// Seconds per view; add BM_RangeWholeView10k's stereo for the whole view.
void BM_MapEvidencePerView(benchmark::State& state) {
  const WholeView& w = WholeView::get();
  const std::vector<ViewRanges> views(32, w.ranged);  // the grids' set-up spread over 32
  MapOptions options;
  options.consistency_pass = state.range(0) != 0;
  MapStats stats;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        build_map_from_ranges(w.spec, w.rig, views, w.model, options, {}, &stats).data());
  state.counters["s/view"] =
      benchmark::Counter(double(state.iterations() * views.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["dropped+unconfirmed+truncated"] =
      double(stats.rays_dropped + stats.rays_unconfirmed + stats.rays_truncated);
}
BENCHMARK(BM_MapEvidencePerView)
    ->ArgName("consistency")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
