// evgrid simulate: renders a scene's whole data set (images, calibration, poses) with its
// exact truth and contact sheets (docs/simulate.md, docs/dataset.md).
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/io/pose_noise_spec.hpp"
#include "evg/sim/pose_noise.hpp"
#include "evg/sim/scene.hpp"
#include "evg/sim/simulate.hpp"
#include "output_guard.hpp"
#include "terminal.hpp"

namespace evg::app {
namespace {

struct SimulateArgs {
  std::string scene_path;
  std::string out_dir;
  std::string pose_noise = "none";
  std::uint64_t seed = 1;
  bool quick = false;
  bool no_imperfections = false;
  bool no_pictures = false;
  bool training_camera = false;
  int threads = 0;
};

void run_simulate(const SimulateArgs& a) {
  refuse_outputs_over_inputs({{"--out", a.out_dir}}, {{"scene", a.scene_path}});
  sim::SimulateOptions options;  // every input is checked before anything is written
  options.seed = a.seed;
  options.pose_noise = io::parse_pose_noise(a.pose_noise);
  options.imperfections = !a.no_imperfections;
  options.pictures = !a.no_pictures;
  options.threads = a.threads;
  options.validate();
  sim::Scene scene = sim::load_scene(a.scene_path);
  // The scene's own training camera wins; the flag adds the default one where it has none.
  if (a.training_camera && !scene.training_camera) scene.training_camera.emplace();
  if (a.quick) sim::make_quick(scene);
  const sim::SimulateResult r = sim::simulate(scene, options, a.out_dir, progress_printer());
  std::printf("data set   %s  (%zu views, %zu camera images, seed %llu)\n", r.out_dir.c_str(),
              r.views, r.images, static_cast<unsigned long long>(a.seed));
  std::printf("calibration residual  %.2f px max (reported vs true, after rectification)\n",
              r.calibration_residual_px);
  std::printf("pose noise  %s\n", io::format_pose_noise(options.pose_noise).c_str());
  std::printf("truth      %zu occupied cells, %zu observed cells of %zu\n", r.occupied_cells,
              r.observed_cells, scene.grid.cell_count());
  if (options.pictures)
    std::printf("pictures   %s/pictures/run.png and one per view\n", r.out_dir.c_str());
  std::fflush(stdout);  // before main() prints the time and peak memory on stderr
}

const RegisterCommand kSimulate{Command{
    "simulate", "Render a scene's trinocular data set with its exact ground truth",
    [](CLI::App& sub) {
      auto a = std::make_shared<SimulateArgs>();
      sub.add_option("scene", a->scene_path, "Scene file (docs/scenes.md)")->required();
      sub.add_option("--out", a->out_dir, "Output data set directory (replaced on success)")
          ->required();
      sub.add_option("--seed", a->seed, "Seed of every random draw of the run")
          ->check(CLI::NonNegativeNumber)  // "-5" would wrap to 2^64 - 5
          ->capture_default_str();
      sub.add_flag("--quick", a->quick,
                   "Small configuration: few views, small images, coarse grid");
      sub.add_option("--pose-noise", a->pose_noise,
                     "Reported-pose noise, e.g. jitter=0.01m,0.5deg,drift=0.002m,0.1deg (per "
                     "view sigma, per stop random-walk sigma); 'none'")
          ->capture_default_str();
      sub.add_flag("--no-imperfections", a->no_imperfections,
                   "Ideal cameras (no distortion, offsets, misalignment, gamma, noise, blur) and "
                   "an exact reported calibration");
      sub.add_flag("--no-pictures", a->no_pictures, "Skip the contact sheets under pictures/");
      sub.add_flag("--training-camera", a->training_camera,
                   "Add the default training camera (docs/scenes.md `training_camera`) when the "
                   "scene has none: one learning-only view per stop");
      sub.add_option("--threads", a->threads, "Worker threads (0: all cores)")
          ->check(CLI::Range(0, 1024))
          ->capture_default_str();
      sub.callback([a] { run_simulate(*a); });
    }}};

}  // namespace
}  // namespace evg::app
