// Cost of a generated world: generating it (layout, structure, clutter settled by Bullet,
// robot checks) per style, and simulating its full-size data set with the truth.
// Issue aims: settling under 2 s, a 100-view world simulated in under 60 s on 2 cores.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "evg/sim/scene.hpp"
#include "evg/sim/simulate.hpp"
#include "evg/worldgen/generate.hpp"

namespace evg::worldgen {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("evg-bench-worldgen-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

GeneratedWorld generate(Style style, std::uint64_t seed, const fs::path& dir) {
  GenerateOptions o;
  o.style = style;
  o.seed = seed;
  return generate_world(o, EVG_SOURCE_DIR "/scenes/assets", (dir / "work").string());
}

void BM_GenerateWorld(benchmark::State& state) {
  const Style style = Style(state.range(0));
  const fs::path dir = scratch("generate");
  int clutter = 0;
  for (auto _ : state) {
    const GeneratedWorld w = generate(style, 1001 + std::uint64_t(state.range(0)), dir);
    clutter = w.clutter;
    benchmark::DoNotOptimize(w.scene_text.data());
  }
  state.counters["clutter"] = clutter;
  state.SetLabel(style_name(style));
  fs::remove_all(dir);
}
BENCHMARK(BM_GenerateWorld)->ArgName("style")->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

/// The full-size data set of one generated world (all its views, images, depth, truth).
void BM_SimulateGeneratedWorld(benchmark::State& state) {
  const Style style = Style(state.range(0));
  const fs::path dir = scratch("simulate");
  const GeneratedWorld w = generate(style, 1001 + std::uint64_t(state.range(0)), dir);
  fs::create_directories(dir / "assets");
  for (const std::string& f : w.asset_files)
    fs::copy_file(fs::path(EVG_SOURCE_DIR "/scenes/assets") / f, dir / "assets" / f);
  std::ofstream(dir / "world.scene", std::ios::binary) << w.scene_text;
  const sim::Scene scene = sim::load_scene((dir / "world.scene").string());
  sim::SimulateOptions options;
  options.pictures = false;
  std::size_t views = 0;
  for (auto _ : state) {
    views = sim::simulate(scene, options, (dir / "dataset").string(), {}).views;
  }
  state.counters["views"] = double(views);
  state.SetLabel(style_name(style));
  fs::remove_all(dir);
}
BENCHMARK(BM_SimulateGeneratedWorld)
    ->ArgName("style")
    ->DenseRange(0, 2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace evg::worldgen
