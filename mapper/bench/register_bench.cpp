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
using evg::test::Box;

evg::GridSpec full_spec() {
  evg::GridSpec s;
  s.dims = {512, 512, 128};
  s.cell_size = 0.02;
  s.origin = {0.0, 0.0, -0.04};
  return s;
}

// The known-answer test's room (tests/mapper/register/register_known_answer_test.cpp): a
// floor, two walls in a corner and four boxes with faces at every offset within a cell, in
// the corner of the full-size grid, so that the working map has the real maps' strides.
std::vector<Box> room() {
  std::vector<Box> boxes = {{{-10, -10, -1}, {10, 10, 0}},    {{0.4, 0.4, 0}, {0.5, 4.7, 1.1}},
                            {{0.4, 4.6, 0}, {4.7, 4.7, 1.1}}, {{1.5, 1.2, 0}, {2.1, 1.6, 0.5}},
                            {{3.0, 2.5, 0}, {3.4, 3.3, 0.8}}, {{2.2, 3.5, 0}, {2.5, 3.8, 0.3}},
                            {{3.8, 1.0, 0}, {4.0, 1.2, 1.1}}};
  for (Box& b : boxes) {
    b.lo = 0.5 * b.lo + Vec3(0.013, 0.007, 0.0);
    b.hi = 0.5 * b.hi + Vec3(0.013, 0.007, 0.0);
  }
  return boxes;
}

const Vec3 kSeen(1.25, 1.25, 0.3);

// 5 cm and 3 degrees, turning about the middle of the room.
Pose the_move() {
  const Vec3 centre(1.28, 1.28, 0.3);
  Pose R = Pose::Identity();
  R.linear() =
      Eigen::AngleAxisd(3 * M_PI / 180, Vec3(0.2, 0.3, 1.0).normalized()).toRotationMatrix();
  Pose T = Eigen::Translation3d(centre) * R * Eigen::Translation3d(-centre);
  T.translation() += Vec3(0.03, -0.035, 0.0166);
  return T;
}

struct Pair {
  evg::DenseGrid<float> partial, working;
};

const Pair& pair() {
  static const Pair p{evg::test::evidence_grid(full_spec(), room(), Pose::Identity(), kSeen, 1.1),
                      evg::test::evidence_grid(full_spec(), room(), the_move())};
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
  state.counters["worst_mm"] =
      1e3 * evg::mapper::worst_displacement(r.T_working_partial, the_move(), cells);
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
