// evgrid learn: tune the sensor model by colour variance (Two Thresholds), resumably.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include "calibration_option.hpp"
#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "evg/io/ranges_io.hpp"
#include "evg/io/staged_output.hpp"
#include "evg/learn/learn.hpp"
#include "evg/stereo/stereo.hpp"
#include "output_guard.hpp"
#include "terminal.hpp"

namespace evg::app {
namespace {

struct LearnArgs {
  std::string calibration;
  bool no_colour_correction = false;
  std::string dataset_dir, out, views, start_model, checkpoint, ranges, stereo_ranges, curve,
      params;
  std::string algorithm = "bobyqa";
  int max_evals = 80, stride = 2;
  double unknown_penalty = 200.0, miss_penalty = 200.0, prediction_weight = 0.0;
  double contradiction_penalty = 0.0;
  bool contradiction_held_out = false, contradiction_above_start = false;
  bool resume = false, no_overhead = false, no_training_camera = false, no_prior_probe = false;
};

std::string beside(const std::string& model_path, const std::string& suffix) {
  std::filesystem::path p(model_path);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

/// The learning views' ranges out of an `evgrid stereo` file, in learning order.
std::vector<evg::ViewRanges> ranges_from_stereo_file(const io::Dataset& ds,
                                                     const std::vector<std::size_t>& views,
                                                     const std::string& path) {
  std::vector<std::string> ids;
  for (std::size_t v : views) ids.push_back(ds.views[v].id);
  io::RangesFile file = io::read_ranges(path);
  std::vector<evg::ViewRanges> out = io::take_views(file, ids, path, "--stereo-ranges");
  std::fprintf(stderr, "ranges of %zu views from %s\n", out.size(), path.c_str());
  return out;
}

/// Stereo ranges of the learning views: read from the cache when resuming, else computed
/// and cached (they do not depend on the sensor model).
std::vector<evg::ViewRanges> learning_ranges(const io::Dataset& ds,
                                             const std::vector<std::size_t>& views,
                                             const std::string& cache, bool resume) {
  if (resume && std::filesystem::exists(cache)) {
    io::RangesFile f = io::read_ranges(cache);
    bool same = f.views.size() == views.size();
    for (std::size_t i = 0; same && i < views.size(); ++i)
      same = f.views[i].view_id == ds.views[views[i]].id;
    if (same) {
      std::fprintf(stderr, "ranges from %s\n", cache.c_str());
      return std::move(f.views);
    }
    std::fprintf(stderr, "%s holds other views: ranging again\n", cache.c_str());
  }
  const mapper::StereoRanger ranger(ds.rig, mapper::StereoParams{});
  const ProgressFn progress = progress_printer();
  io::RangesFile f;
  f.dataset = ds.root;
  for (std::size_t i = 0; i < views.size(); ++i) {
    f.views.push_back(ranger.range_view(ds, views[i]));
    progress("stereo", i + 1, views.size());
  }
  io::write_ranges(cache, f);
  return io::read_ranges(cache).views;  // the quantised ranges, as a resume will see them
}

mapper::LearnOptions learn_options(const LearnArgs& a) {
  mapper::LearnOptions o;
  if (!a.params.empty()) o.parameters = mapper::learned_parameters_by_name(split(a.params));
  o.max_evals = a.max_evals;
  o.algorithm = a.algorithm;
  o.pixel_stride = a.stride;
  o.unknown_penalty = a.unknown_penalty;
  o.miss_penalty = a.miss_penalty;
  o.prediction_weight = a.prediction_weight;
  o.contradiction_penalty = a.contradiction_penalty;
  o.contradiction_held_out = a.contradiction_held_out;
  o.contradiction_above_start = a.contradiction_above_start;
  o.prior_probe = !a.no_prior_probe;
  o.validate();
  return o;
}

void print_evaluation(const mapper::LearnEvaluation& e, std::size_t i, bool resumed, int max,
                      double best) {
  const mapper::Criterion& c = e.criterion;
  char prediction[96] = "";
  if (c.prediction_cost > 0)
    std::snprintf(prediction, sizeof prediction, ", prediction %.1f (%.1f%% at %.1f) grey^2",
                  c.prediction_cost, 100 * c.predicted_fraction, c.prediction_error);
  std::fprintf(stderr,
               "eval %3zu/%d  score %8.2f  best %8.2f  (lean %.1f, fat %.1f grey^2, unknown "
               "%.1f%%, miss %.1f%%%s, contradicted %.2f%%)  %.1f s (map %.1f, colour %.1f)%s\n",
               i + 1, max, c.score, best, c.upper_variance, c.lower_variance,
               100 * c.unknown_fraction, 100 * c.miss_fraction, prediction,
               100 * c.contradicted_fraction, c.seconds, c.map_seconds, c.colour_seconds,
               resumed ? "  [resumed]" : "");
}

/// Whether some training view belongs to a stop of the learning views.
bool has_training_view(const io::Dataset& ds, const std::vector<std::size_t>& views) {
  return std::any_of(ds.views.begin(), ds.views.end(), [&](const io::ViewRecord& t) {
    return t.kind == io::ViewKind::kTraining &&
           std::any_of(views.begin(), views.end(),
                       [&](std::size_t v) { return ds.views[v].stop == t.stop; });
  });
}

/// An option's path, or its default beside OUT.
std::string or_beside(const std::string& path, const std::string& out, const char* suffix) {
  return path.empty() ? beside(out, suffix) : path;
}

void run_learn(const LearnArgs& a) {
  const std::string checkpoint = or_beside(a.checkpoint, a.out, ".checkpoint.json");
  const std::string ranges_cache = or_beside(a.ranges, a.out, ".ranges");
  const std::string curve = or_beside(a.curve, a.out, ".curve.png");
  refuse_outputs_over_inputs({{"--out", a.out},
                              {"--checkpoint", checkpoint},
                              {"--ranges", ranges_cache},
                              {"--curve", curve}},
                             {{"dataset", a.dataset_dir},
                              {"--calibration", a.calibration},
                              {"--start", a.start_model},
                              {"--stereo-ranges", a.stereo_ranges}});
  const mapper::LearnOptions options = learn_options(a);
  const io::Dataset ds =
      read_dataset_calibrated(a.dataset_dir, a.calibration, !a.no_colour_correction);
  const std::vector<std::size_t> views =
      a.views.empty() ? mapper::ground_views(ds) : mapper::parse_ground_view_list(ds, a.views);
  const mapper::SensorModel start =
      a.start_model.empty() ? mapper::SensorModel{} : mapper::load_sensor_model(a.start_model);
  if (options.prediction_weight > 0 && (a.no_training_camera || !has_training_view(ds, views)))
    throw InputError(a.dataset_dir, 0, "--prediction-weight",
                     "needs the training camera's views of the learning stops (simulate "
                     "--training-camera; not with --no-training-camera)");
  mapper::LearnData data;
  data.spec = ds.grid;
  data.rig = ds.rig;
  // The ranges cache and the checkpoint are the state --resume continues from: written at
  // once, kept when the run is killed; the model and the curve are published together.
  std::optional<io::ImmediateWrites> state_writes(std::in_place);
  data.ranges = !a.stereo_ranges.empty() ? ranges_from_stereo_file(ds, views, a.stereo_ranges)
                                         : learning_ranges(ds, views, ranges_cache, a.resume);
  mapper::ColourSourceSelection sel;
  sel.include_overhead = !a.no_overhead;
  sel.include_training = !a.no_training_camera;
  for (std::size_t v : views) {
    sel.view_ids.push_back(ds.views[v].id);
    data.ranges_stops.push_back(ds.views[v].stop);
  }
  data.sources = mapper::load_colour_sources(ds, sel, progress_printer());
  std::fprintf(stderr, "learning %zu parameters on %zu views (%zu images), %d evaluations\n",
               options.parameters.size(), views.size(), data.sources.size(), options.max_evals);
  double best = 0;
  const auto observer = [&](const mapper::LearnEvaluation& e, std::size_t i, bool resumed) {
    best = i == 0 ? e.criterion.score : std::min(best, e.criterion.score);
    print_evaluation(e, i, resumed, options.max_evals, best);
  };
  const mapper::LearnResult r =
      mapper::learn_sensor_model(data, start, options, checkpoint, a.resume, observer);
  state_writes.reset();
  mapper::save_sensor_model(a.out, r.best);
  io::write_png(curve, mapper::plot_learning_curve(r.history));
  const mapper::Criterion& first = r.history.front().criterion;
  std::printf("%s after %zu evaluations (%zu resumed)\n", r.stop_reason.c_str(), r.history.size(),
              r.resumed);
  std::printf("score %.2f -> %.2f (lean %.2f -> %.2f, fat %.2f -> %.2f grey^2)\n", first.score,
              r.best_evaluation.criterion.score, first.upper_variance,
              r.best_evaluation.criterion.upper_variance, first.lower_variance,
              r.best_evaluation.criterion.lower_variance);
  for (std::size_t i = 0; i < options.parameters.size(); ++i)
    std::printf("  %-24s %.4g\n", options.parameters[i].name.c_str(), r.best_evaluation.values[i]);
  std::printf("wrote %s, %s, %s\n", a.out.c_str(), checkpoint.c_str(), curve.c_str());
}

void setup(CLI::App& sub) {
  auto a = std::make_shared<LearnArgs>();
  sub.add_option("dataset", a->dataset_dir, "data set directory")->required();
  sub.add_option("--out", a->out, "learned sensor model (JSON)")->required();
  add_calibration_option(sub, a->calibration, a->no_colour_correction);
  sub.add_option("--views", a->views, "learning views: indices, ranges a-b or ids");
  sub.add_option("--max-evals", a->max_evals, "criterion evaluations, resumed ones included");
  sub.add_flag("--resume", a->resume, "replay the checkpoint and continue");
  sub.add_option("--start", a->start_model, "start from this model (default: hand-set)");
  sub.add_option("--params", a->params, "comma-separated parameters to learn");
  sub.add_option("--algorithm", a->algorithm, "bobyqa, sbplx or neldermead");
  sub.add_option("--checkpoint", a->checkpoint, "default: OUT's .checkpoint.json");
  sub.add_option("--ranges", a->ranges, "stereo cache, default: OUT's .ranges");
  sub.add_option("--stereo-ranges", a->stereo_ranges,
                 "take the learning views' ranges from an `evgrid stereo` file (.evr)");
  sub.add_option("--curve", a->curve, "learning curve PNG, default: OUT's .curve.png");
  sub.add_option("--stride", a->stride, "colour from every n-th pixel");
  sub.add_option("--unknown-penalty", a->unknown_penalty, "grey^2 per fraction unknown");
  sub.add_option("--miss-penalty", a->miss_penalty, "grey^2 per fraction of rays missing");
  sub.add_option("--prediction-weight", a->prediction_weight,
                 "weight of predicting the training camera's images from the others (0: off)");
  sub.add_option("--contradiction-penalty", a->contradiction_penalty,
                 "grey^2 per fraction of the rays' best matches in cells called empty (0: off)");
  sub.add_flag("--contradiction-held-out", a->contradiction_held_out,
               "count each half of the learning stops' matches against the other half's map");
  sub.add_flag("--contradiction-above-start", a->contradiction_above_start,
               "price only contradicting more than the start model does");
  sub.add_flag("--no-overhead", a->no_overhead, "leave the overhead views out");
  sub.add_flag("--no-training-camera", a->no_training_camera,
               "leave the training camera's views out (docs/dataset.md)");
  sub.add_flag("--no-prior-probe", a->no_prior_probe, "map without the Prior Probe");
  sub.callback([a] { run_learn(*a); });
}

const RegisterCommand registered{{"learn", "tune the sensor model by colour variance", setup}};

}  // namespace
}  // namespace evg::app
