// Cost of the procedural materials (surface_albedo is called several times per rendered pixel
// and per truth-cell sample) relative to flat paint, and of loading the default hallway.
#include <benchmark/benchmark.h>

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
