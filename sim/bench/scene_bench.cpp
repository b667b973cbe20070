// Cost of the procedural materials (surface_albedo is called several times per rendered pixel
// and per truth-cell sample) relative to flat paint, and of loading the default hallway.
#include <benchmark/benchmark.h>

#include <array>
#include <vector>

#include "evg/sim/scene.hpp"
#include "evg/sim/scene_noise.hpp"

namespace evg::sim {
namespace {

constexpr int kPoints = 4096;

void BM_SurfaceAlbedo(benchmark::State& state) {
  World world;
  ImageU8 texture(256, 256, 3, 100);
  world.textures.push_back(texture);
  Material m;
  m.name = "m";
  m.pattern = Pattern(state.range(0));
  m.texture = 0;
  m.scale_m = m.pattern == Pattern::kCarpet ? 0.004 : 0.01;
  std::vector<Vec3> points;
  for (int i = 0; i < kPoints; ++i)
    points.emplace_back(0.0137 * i, 1.0 + 0.0071 * (i % 97), 0.5 + 0.0019 * (i % 389));
  const Eigen::Vector2f uv(0.3f, 0.7f);
  for (auto _ : state) {
    double sum = 0;
    for (const auto& p : points) sum += surface_albedo(world, m, p, Vec3::UnitZ(), uv).x();
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}
BENCHMARK(BM_SurfaceAlbedo)
    ->ArgName("pattern")
    ->Arg(int(Pattern::kPaint))
    ->Arg(int(Pattern::kCarpet))
    ->Arg(int(Pattern::kWoodGrain))
    ->Arg(int(Pattern::kLeaf))
    ->Arg(int(Pattern::kChecker))
    ->Arg(int(Pattern::kImage));

// A pixel's four footprint samples of one face: surface_albedo4 (fast: 1) against four
// calls of surface_albedo (its reference, 0), on the same points; items are samples.
void BM_FootprintAlbedo(benchmark::State& state) {
  World world;
  Material m;
  m.name = "m";
  m.pattern = Pattern(state.range(0));
  m.scale_m = m.pattern == Pattern::kCarpet ? 0.004 : 0.008;
  const bool fast = state.range(1) != 0;
  std::vector<std::array<Vec3, 4>> pixels;
  for (int i = 0; i < kPoints / 4; ++i) {
    const Vec3 p(0.0137 * i, 1.0 + 0.0071 * (i % 97), 0.5 + 0.0019 * (i % 389));
    pixels.push_back({p + Vec3(-1e-4, 0, -3e-4), p + Vec3(3e-4, 0, -1e-4), p + Vec3(1e-4, 0, 3e-4),
                      p + Vec3(-3e-4, 0, 1e-4)});
  }
  const std::array<Eigen::Vector2f, 4> uv{};
  for (auto _ : state) {
    double sum = 0;
    for (const auto& q : pixels) {
      if (fast) {
        for (const Vec3& a : surface_albedo4(world, m, q, Vec3::UnitY(), uv)) sum += a.x();
      } else {
        for (std::size_t k = 0; k < 4; ++k)
          sum += surface_albedo(world, m, q[k], Vec3::UnitY(), uv[k]).x();
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}
BENCHMARK(BM_FootprintAlbedo)
    ->ArgNames({"pattern", "fast"})
    ->ArgsProduct({{int(Pattern::kCarpet), int(Pattern::kWoodGrain), int(Pattern::kLeaf)}, {0, 1}});

// value_noise4 (AVX2 lanes where the CPU has them) against value_noise, its reference.
void BM_ValueNoise4(benchmark::State& state) {
  std::vector<std::array<Vec3, 4>> quads;
  for (int i = 0; i < kPoints; i += 4) {
    std::array<Vec3, 4> q;
    for (int k = 0; k < 4; ++k)
      q[std::size_t(k)] = Vec3(0.37 * (i + k), 1.3 * ((i + k) % 97), 0.19 * ((i + k) % 389));
    quads.push_back(q);
  }
  for (auto _ : state) {
    double sum = 0;
    for (const auto& q : quads)
      for (double v : value_noise4(q)) sum += v;
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}
BENCHMARK(BM_ValueNoise4);

void BM_ValueNoise(benchmark::State& state) {
  std::vector<Vec3> points;
  for (int i = 0; i < kPoints; ++i) points.emplace_back(0.37 * i, 1.3 * (i % 97), 0.19 * (i % 389));
  for (auto _ : state) {
    double sum = 0;
    for (const auto& p : points) sum += value_noise(p);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}
BENCHMARK(BM_ValueNoise);

void BM_LoadHallway(benchmark::State& state) {
  const std::string path = std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene";
  for (auto _ : state) benchmark::DoNotOptimize(load_scene(path));
}
BENCHMARK(BM_LoadHallway)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace evg::sim
