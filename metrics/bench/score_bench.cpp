// Scoring speed: the exact EDT against its brute-force reference (side by side, same grid),
// a full 512 x 512 x 128 hallway-like grid classified and scored, and its traversable floor.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "distance_transform_reference.hpp"
#include "evg/metrics/distance_transform.hpp"
#include "evg/metrics/grid_score.hpp"

namespace {

using evg::CellIndex;
using evg::DenseGrid;

std::uint32_t hash(std::uint64_t n) {
  n = (n ^ (n >> 33)) * 0xff51afd7ed558ccdULL;
  n = (n ^ (n >> 33)) * 0xc4ceb9fe1a85ec53ULL;
  return std::uint32_t(n ^ (n >> 33));
}

/// A floor, two walls, a few boxes; observed between the walls.
DenseGrid<std::uint8_t> hallway_truth(CellIndex dims) {
  evg::GridSpec s;
  s.dims = dims;
  DenseGrid<std::uint8_t> t(s);
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const int y0 = ny / 5, y1 = ny - ny / 5;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const bool wall = (j >= y0 - 4 && j <= y0) || (j >= y1 && j <= y1 + 4);
        const bool box = k < nz / 3 && (i % (nx / 4)) < nx / 16 && j > y0 + 8 && j < y0 + 40;
        std::uint8_t f = (k < 2 || wall || box) ? evg::kTruthOccupied : 0;
        if (j >= y0 - 1 && j <= y1 + 1) f |= evg::kTruthObserved;
        t.at(CellIndex(i, j, k)) = f;
      }
  return t;
}

/// The truth with 1 in 8 occupied cells unknown and 1 in 500 free cells occupied.
DenseGrid<float> noisy_evidence(const DenseGrid<std::uint8_t>& truth) {
  DenseGrid<float> e(truth.spec(), -1.0f);
  for (std::size_t n = 0; n < truth.size(); ++n) {
    const std::uint32_t h = hash(n);
    if (truth[n] & evg::kTruthOccupied)
      e[n] = h % 8 == 0 ? 0.0f : 2.0f;
    else if (h % 500 == 0)
      e[n] = 1.0f;
  }
  return e;
}

DenseGrid<std::uint8_t> sparse_features(CellIndex dims) {
  evg::GridSpec s;
  s.dims = dims;
  DenseGrid<std::uint8_t> g(s);
  for (std::size_t n = 0; n < g.size(); ++n) g[n] = hash(n) % 100 == 0;
  return g;
}

void BM_EdtFast(benchmark::State& state) {
  const auto g = sparse_features(CellIndex(48, 48, 24));
  for (auto _ : state)
    benchmark::DoNotOptimize(evg::metrics::squared_distance_transform(g, {0xFF, 1}));
  state.SetItemsProcessed(state.iterations() * g.size());
}

void BM_EdtReference(benchmark::State& state) {
  const auto g = sparse_features(CellIndex(48, 48, 24));
  for (auto _ : state)
    benchmark::DoNotOptimize(evg::metrics::squared_distance_transform_reference(g, {0xFF, 1}));
  state.SetItemsProcessed(state.iterations() * g.size());
}

void BM_EdtFull(benchmark::State& state) {
  const auto t = hallway_truth(CellIndex(512, 512, 128));
  for (auto _ : state)
    benchmark::DoNotOptimize(evg::metrics::squared_distance_transform(t, {1, 1}));
  state.SetItemsProcessed(state.iterations() * t.size());
}

void BM_ClassifyAndScoreFull(benchmark::State& state) {
  const auto truth = hallway_truth(CellIndex(512, 512, 128));
  const auto evidence = noisy_evidence(truth);
  for (auto _ : state) {
    const auto classes = evg::metrics::classify(evidence, {});
    benchmark::DoNotOptimize(evg::metrics::score_classes(classes, truth, 0.0, {}));
  }
  state.SetItemsProcessed(state.iterations() * truth.size());
}

/// The traversable floor of the default robot (0.8 m, radius 0.25 m = 12.5 cells of 2 cm).
void BM_TraversableFull(benchmark::State& state) {
  const auto truth = hallway_truth(CellIndex(512, 512, 128));
  const auto classes = evg::metrics::classify(noisy_evidence(truth), {});
  for (auto _ : state)
    benchmark::DoNotOptimize(evg::metrics::score_traversable(classes, truth, 0.0, {}));
  state.SetItemsProcessed(state.iterations() * truth.size());
}

}  // namespace

BENCHMARK(BM_EdtFast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EdtReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EdtFull)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_ClassifyAndScoreFull)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_TraversableFull)->Unit(benchmark::kMillisecond)->Iterations(3);
