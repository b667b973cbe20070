// Registration of one partial map against a working map (docs/performance.md): the analytic
// room of the registration tests in a grid of the full hallway's size (512 x 512 x 128 cells of
// 2 cm), the working map moved by 5 cm and 3 degrees; the default parameters (30,000 samples
// asked for, three levels).
#include <benchmark/benchmark.h>

#include <cmath>

#include "evg/register/register.hpp"
#include "evg/testing/evidence_grid_synthetic.hpp"

namespace {

using evg::Pose;
using evg::Vec3;

evg::GridSpec full_spec() {
  evg::GridSpec s;
  s.dims = {512, 512, 128};
  s.cell_size = 0.02;
  s.origin = {0.0, 0.0, -0.04};
  return s;
}

// The known-answer test's corner room sits in the corner of the full-size grid, so that the
// working map has the real maps' strides.
const Vec3 kSeen(1.25, 1.25, 0.3);

struct Pair {
  evg::DenseGrid<float> partial, working;
};

const Pair& pair() {
  static const Pair p{
      evg::test::evidence_grid(full_spec(), evg::test::corner_room(), Pose::Identity(), kSeen, 1.1),
      evg::test::evidence_grid(full_spec(), evg::test::corner_room(),
                               evg::test::corner_room_move())};
  return p;
}

void BM_RegisterSamples(benchmark::State& state) {
  const evg::mapper::RegisterParams params;
  const auto samples = evg::mapper::prepare_samples(pair().partial, params);
  const evg::mapper::RegistrationTarget target(pair().working, params);
  const auto cells = evg::mapper::occupied_cells_within(pair().partial, kSeen, 5.0);
  evg::mapper::RegisterResult r;
  for (auto _ : state) {
    r = evg::mapper::register_samples(target, samples, Pose::Identity(), params);
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["lm_iterations"] = r.iterations;
  state.counters["converged"] = r.converged;
  state.counters["samples"] = double(r.samples);
  state.counters["worst_mm"] = 1e3 * evg::mapper::worst_displacement(
                                         r.T_working_partial, evg::test::corner_room_move(), cells);
}
BENCHMARK(BM_RegisterSamples)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RegistrationTarget(benchmark::State& state) {
  const evg::mapper::RegisterParams params;
  for (auto _ : state) {
    const evg::mapper::RegistrationTarget target(pair().working, params);
    benchmark::DoNotOptimize(target.levels());
  }
}
BENCHMARK(BM_RegistrationTarget)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PrepareSamples(benchmark::State& state) {
  const evg::mapper::RegisterParams params;
  for (auto _ : state) {
    const auto samples = evg::mapper::prepare_samples(pair().partial, params);
    benchmark::DoNotOptimize(samples.points.size());
  }
}
BENCHMARK(BM_PrepareSamples)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
