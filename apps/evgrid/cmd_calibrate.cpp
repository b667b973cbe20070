// evgrid calibrate: refine a data set's reported rig calibration from its own textured images
// (trinocular self-calibration, docs/calibration.md) and write it as a calibration file that
// `stereo`, `map`, `render` and `learn` take with --calibration.
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "evg/calibrate/self_calibration.hpp"
#include "evg/io/calibration_io.hpp"
#include "output_guard.hpp"
#include "terminal.hpp"

namespace evg::app {
namespace {

struct CalibrateArgs {
  std::string dataset_dir, out;
  mapper::SelfCalibrationParams params;
};

void print_corrections(const mapper::RigRefinement& r, const Rig& rig) {
  std::printf(
      "camera   rotation [px]            focal [px]  k1 [px]  (last round, at the corner)\n");
  for (std::size_t c = 0; c < r.corrections.size(); ++c) {
    const auto& k = r.corrections[c];
    std::printf("%-8s %6.2f %6.2f %6.2f      %8.2f  %7.2f\n", rig.cameras[c].name.c_str(),
                k.rotation_px.x(), k.rotation_px.y(), k.rotation_px.z(), k.focal_px, k.k1_px);
  }
}

void run_calibrate(const CalibrateArgs& a) {
  refuse_outputs_over_inputs({{"--out", a.out}}, {{"dataset", a.dataset_dir}});
  const io::Dataset dataset = io::read_dataset(a.dataset_dir);
  const mapper::SelfCalibration sc = mapper::self_calibrate(dataset, a.params, progress_printer());
  io::CalibrationFile file;
  file.dataset = dataset.name;
  file.method = "self-calibration";
  file.rig = sc.refinement.rig;
  file.rms_per_round_px = sc.rms_per_round_px;
  file.views = sc.views;
  file.observations = sc.refinement.observations;
  io::write_calibration(a.out, file);
  std::printf("self-calibration from %d views, %d matches (%d inliers) in the last round\n",
              sc.views, sc.refinement.observations, sc.refinement.inliers);
  std::printf("robust reprojection RMS per round [px]:");
  for (double v : sc.rms_per_round_px) std::printf(" %.3f", v);
  std::printf("\n");
  print_corrections(sc.refinement, dataset.rig);
  std::printf("wrote %s\n", a.out.c_str());
}

const RegisterCommand kCalibrate{
    {"calibrate", "Refine the reported rig calibration from the textured images",
     [](CLI::App& sub) {
       auto a = std::make_shared<CalibrateArgs>();
       mapper::SelfCalibrationParams& p = a->params;
       sub.add_option("dataset", a->dataset_dir, "data set directory")->required();
       sub.add_option("--out", a->out, "calibration file to write (JSON)")->required();
       sub.add_option("--views", p.views, "views to match, spread over the run")
           ->capture_default_str();
       sub.add_option("--features", p.features_per_view, "most distinctive matches per view")
           ->capture_default_str();
       sub.add_option("--rounds", p.rounds, "match and refine this many times")
           ->capture_default_str();
       sub.add_option("--floor-sigma", p.floor_sigma_m,
                      "how well floor points' height is known [m]; 0: no floor term")
           ->capture_default_str();
       sub.add_option("--floor-band", p.floor_band_m, "floor points lie this close to it [m]")
           ->capture_default_str();
       sub.add_option("--prior", p.prior_px, "prior width of each correction [px]")
           ->capture_default_str();
       sub.callback([a] { run_calibrate(*a); });
     }}};

}  // namespace
}  // namespace evg::app
