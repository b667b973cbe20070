// evgrid calibrate: refine a data set's reported rig calibration from its own textured images
// (trinocular self-calibration, docs/calibration.md), fit each camera's colour gammas against
// the reference camera from the plain images, and write both as a calibration file that
// `stereo`, `map`, `render` and `learn` take with --calibration.
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <utility>

#include "command.hpp"
#include "evg/calibrate/colour_calibration.hpp"
#include "evg/calibrate/rig_check.hpp"
#include "evg/calibrate/self_calibration.hpp"
#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/calibration_io.hpp"
#include "output_guard.hpp"
#include "terminal.hpp"

namespace evg::app {
namespace {

struct CalibrateArgs {
  std::string dataset_dir, out, colour_samples, fitted;
  mapper::SelfCalibrationParams params;
  mapper::RigCheckParams check;
  bool no_check = false;
  mapper::ColourCalibrationParams colour;
  bool no_colour = false;
};

/// Most pairs per camera and channel in the --colour-samples file (evenly thinned): enough for
/// a plot.
constexpr std::size_t kPlotPairs = 4000;

// The samples behind the fit, for scripts/plot-colour-gamma: per camera and channel, pairs of
// [reference, other] in grey levels.
void write_colour_samples(const std::string& path, const io::Dataset& dataset,
                          const mapper::ColourFit& fit) {
  using nlohmann::json;
  json cameras = json::array();
  for (std::size_t c = 0; c < fit.samples.size(); ++c) {
    json channels = json::array();
    for (const auto& pairs : fit.samples[c]) {
      json list = json::array();
      const std::size_t step = pairs.size() / kPlotPairs + 1;
      for (std::size_t i = 0; i < pairs.size(); i += step)
        list.push_back({std::round(pairs[i].reference * 25500.0) / 100.0,
                        std::round(pairs[i].other * 25500.0) / 100.0});
      channels.push_back(list);
    }
    const Vec3& g = fit.calibration.gamma[c];
    cameras.push_back({{"name", dataset.rig.cameras[c].name},
                       {"gamma", {g[0], g[1], g[2]}},
                       {"samples", fit.calibration.samples[c]},
                       {"pairs_grey", channels}});
  }
  const json j = {{"format", "evgrid-colour-samples"},
                  {"dataset", dataset.name},
                  {"reference_camera", fit.calibration.reference_camera},
                  {"views", fit.calibration.views},
                  {"cameras", cameras}};
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << j.dump() << "\n";
    if (!out.flush()) throw IoError(path, "write failed");
  });
}

void print_colour(const io::ColourCalibration& k, const Rig& rig) {
  std::printf("colour gammas against %s from %d views (c' = 1 - (1 - c)^gamma):\n",
              rig.cameras[std::size_t(k.reference_camera)].name.c_str(), k.views);
  std::printf("camera   gamma R  gamma G  gamma B   samples R/G/B          rms R/G/B [grey]\n");
  for (std::size_t c = 0; c < k.gamma.size(); ++c) {
    if (int(c) == k.reference_camera) continue;
    std::printf("%-8s %7.4f  %7.4f  %7.4f   %6d %6d %6d   %5.2f %5.2f %5.2f\n",
                rig.cameras[c].name.c_str(), k.gamma[c][0], k.gamma[c][1], k.gamma[c][2],
                k.samples[c][0], k.samples[c][1], k.samples[c][2], k.rms_grey[c][0],
                k.rms_grey[c][1], k.rms_grey[c][2]);
  }
}

void print_corrections(const mapper::RigRefinement& r, const Rig& rig) {
  std::printf(
      "camera   rotation [px]            focal [px]  k1 [px]  (last round, at the corner)\n");
  for (std::size_t c = 0; c < r.corrections.size(); ++c) {
    const auto& k = r.corrections[c];
    std::printf("%-8s %6.2f %6.2f %6.2f      %8.2f  %7.2f\n", rig.cameras[c].name.c_str(),
                k.rotation_px.x(), k.rotation_px.y(), k.rotation_px.z(), k.focal_px, k.k1_px);
  }
}

void print_choice(const mapper::RigChoice& c, const Rig& rig) {
  std::printf("fitted correction per camera [px] (tolerance %.2f):", c.tolerance_px);
  for (std::size_t i = 0; i < c.correction_px.size(); ++i)
    std::printf(" %s %.2f", rig.cameras[i].name.c_str(), c.correction_px[i]);
  std::printf("\n");
  if (c.reported.views > 0)
    for (const auto& [name, g] : {std::pair{"reported", c.reported}, std::pair{"fitted", c.fitted}})
      std::printf(
          "rig check, %-8s rig: %d views, %d features, %d distinctive (%.4f), %d at "
          "the floor height (%.4f), median cost %.1f\n",
          name, g.views, g.features, g.distinct, g.distinct_fraction(), g.at_floor,
          g.floor_fraction(), g.median_cost);
  std::printf("kept the %s rig: %s\n", c.kept_fitted ? "fitted" : "reported", c.reason.c_str());
}

// --fitted FILE: the rig of a calibration file made before, as if the fit had just made it on
// the views it uses with these parameters, so that the guard can check it without fitting again.
mapper::SelfCalibration fitted_before(const io::Dataset& dataset, const std::string& path,
                                      const mapper::SelfCalibrationParams& params) {
  const io::CalibrationFile f = io::read_calibration(path);
  io::Dataset check = dataset;
  io::apply_calibration(check, f, path, false);  // refuses a rig that does not fit the data set
  mapper::SelfCalibration sc;
  sc.refinement.rig = f.rig;
  sc.refinement.observations = f.observations;
  sc.views = f.views;
  sc.view_indices = mapper::self_calibration_views(dataset, params);
  sc.rms_per_round_px = f.rms_per_round_px;
  return sc;
}

void run_calibrate(const CalibrateArgs& a) {
  refuse_outputs_over_inputs({{"--out", a.out}, {"--colour-samples", a.colour_samples}},
                             {{"dataset", a.dataset_dir}, {"--fitted", a.fitted}});
  if (!a.fitted.empty() && a.no_check)
    throw InputError("calibrate", 0, "--fitted", "is there to be checked (no --no-check)");
  if (a.no_colour && !a.colour_samples.empty())
    throw InputError("calibrate", 0, "--colour-samples", "needs the colour fit (no --no-colour)");
  a.colour.validate("calibrate");
  a.check.validate("calibrate");
  const io::Dataset dataset = io::read_dataset(a.dataset_dir);
  const mapper::SelfCalibration sc =
      a.fitted.empty() ? mapper::self_calibrate(dataset, a.params, progress_printer())
                       : fitted_before(dataset, a.fitted, a.params);
  mapper::RigChoice choice;
  if (a.no_check) {
    choice.kept_fitted = true;
    choice.reason = "not checked (--no-check)";
    for (std::size_t i = 0; i < dataset.rig.size(); ++i)
      choice.correction_px.push_back(
          mapper::correction_size_px(dataset.rig.cameras[i], sc.refinement.rig.cameras[i]));
  } else {
    choice = mapper::choose_rig(dataset, sc, a.params, a.check, progress_printer());
  }
  io::CalibrationFile file;
  file.dataset = dataset.name;
  file.method = "self-calibration";
  file.rig = choice.kept_fitted ? sc.refinement.rig : dataset.rig;
  file.rig_choice = {choice.kept_fitted ? "fitted" : "reported", choice.reason,
                     a.no_check ? 0.0 : choice.tolerance_px, choice.correction_px};
  file.rms_per_round_px = sc.rms_per_round_px;
  file.views = sc.views;
  file.observations = sc.refinement.observations;
  mapper::ColourFit colour;
  if (!a.no_colour) {
    colour = mapper::calibrate_colour(dataset, file.rig, a.colour, progress_printer());
    file.colour = colour.calibration;
  }
  io::write_calibration(a.out, file);
  if (!a.colour_samples.empty()) write_colour_samples(a.colour_samples, dataset, colour);
  std::printf(
      "self-calibration from %d views, %d matches (%d inliers, %d on the floor) in the last "
      "round\n",
      sc.views, sc.refinement.observations, sc.refinement.inliers, sc.refinement.floor_points);
  std::printf("robust reprojection RMS per round [px]:");
  for (double v : sc.rms_per_round_px) std::printf(" %.3f", v);
  std::printf("\n");
  print_corrections(sc.refinement, dataset.rig);
  print_choice(choice, dataset.rig);
  if (!a.no_colour) print_colour(file.colour, dataset.rig);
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
       sub.add_flag("--spread-views", p.spread_headings,
                    "spread the fit's views over the stops' headings too, not only the run");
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
       sub.add_option("--tolerance", a->check.tolerance_px,
                      "refuse a fit that moves any pixel further than this from where the "
                      "reported rig puts it [px]; 0: no limit")
           ->capture_default_str();
       sub.add_option("--check-views", a->check.views,
                      "views the fit did not use, matched with both rigs to choose between them")
           ->capture_default_str();
       sub.add_option("--fitted", a->fitted,
                      "check the rig of this calibration file (fitted before with the same "
                      "--views) instead of fitting again");
       sub.add_flag("--no-check", a->no_check,
                    "keep the fitted rig unchecked (no tolerance, no check views)");
       mapper::ColourCalibrationParams& k = a->colour;
       sub.add_option("--colour-views", k.views, "views whose plain images the gammas are fit to")
           ->capture_default_str();
       sub.add_option("--colour-reference", k.reference_camera,
                      "camera the others' colour is corrected to")
           ->capture_default_str();
       sub.add_option("--colour-max-std", k.max_patch_std_grey,
                      "patches rougher than this hold an edge and are excised [grey levels]")
           ->capture_default_str();
       sub.add_flag("--no-colour", a->no_colour, "fit no colour gammas (the file says none)");
       sub.add_option("--colour-samples", a->colour_samples,
                      "also write the colour samples and fits as JSON (scripts/plot-colour-gamma)");
       sub.callback([a] { run_calibrate(*a); });
     }}};

}  // namespace
}  // namespace evg::app
