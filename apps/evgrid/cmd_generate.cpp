// evgrid generate: a seed becomes a world -- an ordinary scene file with corridors, rooms,
// doors, pillars, lights, settled clutter and a traverse the robot can drive (docs/worlds.md).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/worldgen/generate.hpp"
#include "output_guard.hpp"

namespace evg::app {
namespace {

namespace fs = std::filesystem;

struct GenerateArgs {
  std::uint64_t seed = 1;
  std::string out, style = "corridor", assets = EVG_SCENE_ASSETS;
  worldgen::GenerateOptions options;
  bool no_clutter = false;
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A scratch folder beside the output, removed however the run ends.
class ScratchDir {
 public:
  explicit ScratchDir(const fs::path& beside)
      : path_(beside.parent_path() /
              ("." + beside.filename().string() + ".generate-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

void run_generate(GenerateArgs a) {
  refuse_outputs_over_inputs({{"--out", a.out}}, {{"--assets", a.assets}});
  if (fs::path(a.out).extension() != ".scene")
    throw InputError("", 0, "--out", "must name a .scene file, got '" + a.out + "'");
  if (!fs::is_directory(a.assets))
    throw InputError("", 0, "--assets", "not a folder: '" + a.assets + "'");
  a.options.seed = a.seed;
  a.options.style = worldgen::parse_style(a.style);
  a.options.clutter = !a.no_clutter;
  a.options.validate();
  const fs::path out = fs::absolute(a.out);
  fs::create_directories(out.parent_path());
  worldgen::GeneratedWorld world;
  {
    ScratchDir scratch(out);
    world = worldgen::generate_world(a.options, a.assets, scratch.path());
  }
  // The models it refers to go beside it, under assets/; a different file there is kept.
  const fs::path assets_out = out.parent_path() / "assets";
  for (const std::string& f : world.asset_files)
    if (fs::exists(assets_out / f) &&
        read_all(assets_out / f) != read_all(fs::path(a.assets) / f))
      throw InputError((assets_out / f).string(), 0, "--out",
                       "a different file is already there; the world needs the one in " +
                           a.assets);
  if (!world.asset_files.empty()) fs::create_directories(assets_out);
  for (const std::string& f : world.asset_files)
    if (!fs::exists(assets_out / f))
      io::write_atomically((assets_out / f).string(), [&](const std::string& tmp) {
        fs::copy_file(fs::path(a.assets) / f, tmp, fs::copy_options::overwrite_existing);
      });
  io::write_atomically(out.string(), [&](const std::string& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << world.scene_text;
    if (!f) throw IoError(tmp, "write failed");
  });
  std::printf("world      %s  (%s, seed %llu, %d attempt%s)\n", a.out.c_str(), a.style.c_str(),
              static_cast<unsigned long long>(a.seed), world.attempts,
              world.attempts == 1 ? "" : "s");
  std::printf("plan       %.1f x %.1f m: %d zones, %d rooms, %d doors, %d pillars, %d lights\n",
              world.extent_m[0], world.extent_m[1], world.zones, world.rooms, world.doors,
              world.pillars, world.lights);
  std::printf("traverse   %.1f m, %d stops x 4 headings\n", world.path_length_m, world.stops);
  std::printf("clutter    %d bodies settled in %d steps (max penetration %.1f mm), %d taken "
              "off the path\n",
              world.clutter, world.settle_steps, world.max_penetration_m * 1000,
              world.clutter_dropped);
  std::fflush(stdout);
}

const RegisterCommand kGenerate{Command{
    "generate", "Generate a world (a scene file) from a seed", [](CLI::App& sub) {
      auto a = std::make_shared<GenerateArgs>();
      sub.add_option("seed", a->seed, "Seed: the same seed and options give the same file")
          ->required()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--out", a->out, "Scene file to write (its models go to assets/ beside it)")
          ->required();
      sub.add_option("--style", a->style, "corridor, office or loop")->default_val("corridor");
      sub.add_option("--assets", a->assets, "Folder of the clutter and poster models")
          ->default_val(a->assets);
      sub.add_flag("--no-clutter", a->no_clutter, "Structure only: no settled clutter");
      sub.add_option("--robot-radius", a->options.robot_radius_m, "Robot body radius [m]")
          ->default_val(a->options.robot_radius_m);
      sub.add_option("--robot-height", a->options.robot_height_m, "Robot body height [m]")
          ->default_val(a->options.robot_height_m);
      sub.add_option("--max-stops", a->options.max_stops, "Stops along the path (4 views each)")
          ->default_val(a->options.max_stops);
      sub.callback([a] { run_generate(*a); });
    }}};

}  // namespace
}  // namespace evg::app
