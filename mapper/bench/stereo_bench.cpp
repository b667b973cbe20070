// Stereo front end speed on a 10,000-feature trinocular view (640x480, synthetic corridor,
// default parameters): the whole view (rectify + means + interest + match) on both cores, each
// stage on one thread (its CPU time is the stage's whole work, a load-independent figure on a
// busy machine), and the fast matcher beside the plain reference matcher on the same features.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "evg/stereo/stereo.hpp"
#include "evg/testing/stereo_synthetic.hpp"
#include "matcher_kernel.hpp"
#include "matcher_reference.hpp"

namespace {

using namespace evg;
using namespace evg::mapper;

struct BenchView {
  evg::Rig rig = evg::make_equilateral_rig(evg::EquilateralRigParams{});
  StereoParams params;
  SyntheticShot shot;
  std::unique_ptr<StereoRanger> ranger;
  MatchView view;
  std::vector<InterestPoint> points;

  BenchView() {
    SyntheticScene scene = SyntheticScene::corridor(-0.4, 6.0, 1.1);
    for (auto& plane : scene.planes) plane.texture_cell_m = 0.004;  // enough maxima for 10,000
    shot = render_synthetic(scene, rig, evg::Pose::Identity());
    ranger = std::make_unique<StereoRanger>(rig, params);
    view = ranger->prepare(shot.images, evg::Pose::Identity());
    points = pick_interest_points(view.images, ranger->sectors(), params,
                                  ranger->setup().window.radius + 1);
  }
  static const BenchView& get() {
    static const BenchView v;
    return v;
  }
};

std::vector<InterestPoint> first(const std::vector<InterestPoint>& p, std::size_t n) {
  return {p.begin(), p.begin() + std::min(n, p.size())};
}

// The figure: one 10,000-feature view, raw images in, ranged features out, 2 cores.
void BM_RangeWholeView10k(benchmark::State& state) {
  const BenchView& b = BenchView::get();
  for (auto _ : state)
    benchmark::DoNotOptimize(b.ranger->range_images(b.shot.images, evg::Pose::Identity(), "v"));
  state.counters["features"] = double(b.points.size());
  state.SetLabel(window_dot_isa());
}
BENCHMARK(BM_RangeWholeView10k)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RangeWholeView10kOneThread(benchmark::State& state) {
  const BenchView& b = BenchView::get();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state)
    benchmark::DoNotOptimize(b.ranger->range_images(b.shot.images, evg::Pose::Identity(), "v"));
}
BENCHMARK(BM_RangeWholeView10kOneThread)->Unit(benchmark::kMillisecond);

// The rubber sheet's saving: the whole view on one thread with a 1-px fine search, plain and
// through the field (the corrected remap tables are rebuilt and the field re-solved per view),
// against the default 2-px search above.
void BM_RangeWholeView10kFine1OneThread(benchmark::State& state) {
  const BenchView& b = BenchView::get();
  StereoParams p = b.params;
  p.fine_radius_px = 1;
  const StereoRanger ranger(b.rig, p);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state)
    benchmark::DoNotOptimize(ranger.range_images(b.shot.images, evg::Pose::Identity(), "v"));
}
BENCHMARK(BM_RangeWholeView10kFine1OneThread)->Unit(benchmark::kMillisecond);

void BM_RangeWholeView10kFine1RubberSheetOneThread(benchmark::State& state) {
  const BenchView& b = BenchView::get();
  StereoParams p = b.params;
  p.fine_radius_px = 1;
  const StereoRanger ranger(b.rig, p);
  RubberSheet sheet = ranger.make_rubber_sheet(RubberSheetParams{});
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state)
    benchmark::DoNotOptimize(ranger.range_images(b.shot.images, evg::Pose::Identity(), "v", sheet));
}
BENCHMARK(BM_RangeWholeView10kFine1RubberSheetOneThread)->Unit(benchmark::kMillisecond);

// Stages, one thread each: rectification with window means, the interest operator, matching.
void BM_PrepareOneThread(benchmark::State& state) {
  const BenchView& b = BenchView::get();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state)
    benchmark::DoNotOptimize(b.ranger->prepare(b.shot.images, evg::Pose::Identity()));
}
BENCHMARK(BM_PrepareOneThread)->Unit(benchmark::kMillisecond);

void BM_InterestOneThread(benchmark::State& state) {
  const BenchView& b = BenchView::get();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state)
    benchmark::DoNotOptimize(pick_interest_points(b.view.images, b.ranger->sectors(), b.params,
                                                  b.ranger->setup().window.radius + 1));
}
BENCHMARK(BM_InterestOneThread)->Unit(benchmark::kMillisecond);

void BM_MatchView10kOneThread(benchmark::State& state) {
  const BenchView& b = BenchView::get();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state)
    benchmark::DoNotOptimize(match_features(b.view, b.ranger->setup(), b.points));
}
BENCHMARK(BM_MatchView10kOneThread)->Unit(benchmark::kMillisecond);

// Side by side on the same 200 features, one thread: the ratio of these two is the speed-up
// (the fast one includes its per-view tables, built here for 200 features only).
void BM_MatchFast200OneThread(benchmark::State& state) {
  const BenchView& b = BenchView::get();
  const auto pts = first(b.points, 200);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state) benchmark::DoNotOptimize(match_features(b.view, b.ranger->setup(), pts));
}
BENCHMARK(BM_MatchFast200OneThread)->Unit(benchmark::kMillisecond);

void BM_MatchReference200(benchmark::State& state) {
  const BenchView& b = BenchView::get();
  const auto pts = first(b.points, 200);
  for (auto _ : state)
    for (const auto& p : pts)
      benchmark::DoNotOptimize(match_feature_reference(b.view, b.ranger->setup(), p));
}
BENCHMARK(BM_MatchReference200)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
