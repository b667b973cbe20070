// evgrid likelihood: how well the sensor model's match-curve posterior is calibrated against
// the truth, its reliability diagram, and a fit of its noise sigma and gross-error rate by log loss
// (docs/sensor-model.md, "Calibration").
#include <algorithm>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/evidence/probability.hpp"
#include "evg/evidence/sensor_model.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/ranges_io.hpp"
#include "evg/map/map_builder.hpp"
#include "evg/metrics/likelihood_calibration.hpp"
#include "output_guard.hpp"
#include "plot_script.hpp"
#include "registration_report.hpp"
#include "terminal.hpp"

#ifndef EVG_PLOT_LIKELIHOOD
#define EVG_PLOT_LIKELIHOOD "scripts/plot-likelihood"
#endif

namespace evg::app {
namespace {

struct LikelihoodArgs {
  std::string dataset, ranges, model_path, views, json_out, save_model, plot;
  std::vector<std::string> fit;  ///< parameters to fit
  int bins = 10;
};

/// The parameters --fit may name, with their search bounds (the scan runs over the first).
const std::vector<metrics::FitParameter>& fittable() {
  static const std::vector<metrics::FitParameter> params{
      {"noise_sigma_grey", 0.25, 20.0, 0.5, true},
      {"gross_error_probability", 0.0, 0.9, 0.1, false},
      {"gross_error_uniqueness", 0.01, 20.0, 1.0, true},
  };
  return params;
}

std::vector<metrics::FitParameter> parameters_to_fit(const std::vector<std::string>& names) {
  std::vector<metrics::FitParameter> out;
  // In fittable()'s order, so the scan always runs over the noise sigma when it is fitted.
  for (const metrics::FitParameter& p : fittable())
    if (std::find(names.begin(), names.end(), p.name) != names.end()) out.push_back(p);
  for (const std::string& n : names)
    if (std::none_of(fittable().begin(), fittable().end(),
                     [&](const metrics::FitParameter& p) { return p.name == n; }))
      throw InputError(
          "--fit", 0, n,
          "can fit noise_sigma_grey, gross_error_probability and gross_error_uniqueness only");
  return out;
}

metrics::PosteriorFn posterior_of(const mapper::SensorModel& model) {
  return [model](const RangedFeature& f) { return mapper::range_probabilities(f, model); };
}

nlohmann::json calibration_json(const metrics::LikelihoodCalibration& c,
                                const mapper::SensorModel& model) {
  nlohmann::json j = nlohmann::json::parse(metrics::likelihood_calibration_json(c));
  for (const metrics::FitParameter& p : fittable())  // the model's values of what --fit moves
    j[p.name] = model.*mapper::sensor_parameter_member(p.name);
  return j;
}

void validate(const LikelihoodArgs& a) {
  if (a.bins < 2 || a.bins > 1000)
    throw InputError("--bins", 0, std::to_string(a.bins), "must be in 2..1000");
  (void)parameters_to_fit(a.fit);
  if (!a.save_model.empty() && a.fit.empty())
    throw InputError("--save-model", 0, a.save_model,
                     "only with --fit (it saves the fitted model)");
  if (!a.plot.empty() && a.json_out.empty())
    throw InputError("--plot", 0, a.plot, "needs --json (the plot is drawn from it)");
}

void run(const LikelihoodArgs& a) {
  refuse_outputs_over_inputs(
      {{"--json", a.json_out}, {"--save-model", a.save_model}, {"--plot", a.plot}},
      {{"--truth", a.dataset}, {"--ranges", a.ranges}, {"--model", a.model_path}});
  validate(a);
  mapper::SensorModel model =
      a.model_path.empty() ? mapper::SensorModel() : mapper::load_sensor_model(a.model_path);
  io::RangesFile ranges = io::read_ranges(a.ranges);
  if (!a.views.empty()) {
    const io::Dataset dataset = io::read_dataset(a.dataset);
    std::vector<std::string> ids;
    for (std::size_t v : mapper::parse_view_list(dataset, a.views))
      ids.push_back(dataset.views[v].id);
    ranges.views = io::take_views(ranges, ids, a.ranges, "--views");
  }
  const ProgressFn progress = progress_printer();
  const metrics::TrueHypotheses truths = metrics::true_hypotheses(ranges, a.dataset, progress);
  std::printf(
      "%zu views: %zu features with a true hypothesis (%zu saw nothing, %zu outside the search, "
      "%zu unranged)\n",
      ranges.views.size(), truths.features.size(), truths.no_truth, truths.outside_search,
      truths.unranged);
  if (truths.features.empty())
    throw InputError(a.ranges, 0, "views", "no feature has a true hypothesis to judge");
  nlohmann::json j;
  j["format"] = "evgrid-likelihood";
  j["schema_version"] = 1;
  j["ranges"] = a.ranges;
  j["views"] = ranges.views.size();
  j["no_truth"] = truths.no_truth;
  j["outside_search"] = truths.outside_search;
  const auto given = metrics::measure_likelihood(ranges, truths, posterior_of(model), a.bins);
  std::printf("\nthe model as given (noise_sigma_grey %g):\n%s", model.noise_sigma_grey,
              metrics::format_likelihood_calibration(given).c_str());
  j["given"] = calibration_json(given, model);
  if (!a.fit.empty()) {
    const std::vector<metrics::FitParameter> params = parameters_to_fit(a.fit);
    auto with = [&](mapper::SensorModel m, const std::vector<double>& values) {
      for (std::size_t i = 0; i < params.size(); ++i)
        m.*mapper::sensor_parameter_member(params[i].name, "--fit") = values[i];
      return m;
    };
    const metrics::LikelihoodFit fit = metrics::fit_likelihood(
        ranges, truths,
        [&](const std::vector<double>& values) { return posterior_of(with(model, values)); },
        params);
    model = with(model, fit.values);
    const auto fitted = metrics::measure_likelihood(ranges, truths, posterior_of(model), a.bins);
    std::printf("\nfitted (mean log loss %.4f, %d evaluations):", fit.mean_log_loss,
                fit.evaluations);
    for (std::size_t i = 0; i < params.size(); ++i) {
      std::printf(" %s %.4g", params[i].name.c_str(), fit.values[i]);
      j["fit"]["values"][params[i].name] = fit.values[i];
    }
    std::printf("\n%s", metrics::format_likelihood_calibration(fitted).c_str());
    j["fitted"] = calibration_json(fitted, model);
    j["fit"]["mean_log_loss"] = fit.mean_log_loss;
    j["fit"]["evaluations"] = fit.evaluations;
    j["fit"]["scan_parameter"] = params[0].name;
    for (const metrics::FitPoint& p : fit.scan)
      j["fit"]["scan"].push_back({{"value", p.value}, {"mean_log_loss", p.mean_log_loss}});
    if (!a.save_model.empty()) {
      mapper::save_sensor_model(a.save_model, model);
      std::printf("wrote %s\n", a.save_model.c_str());
    }
  }
  if (!a.json_out.empty()) {
    write_json_file(a.json_out, j, 2);
    std::printf("wrote %s\n", a.json_out.c_str());
  }
  if (!a.plot.empty()) plot_with_script(EVG_PLOT_LIKELIHOOD, a.json_out, a.plot);
}

const RegisterCommand kLikelihood{
    {"likelihood",
     "Judge the sensor model's match-curve probabilities against the truth (reliability "
     "diagram); --fit fits its noise sigma",
     [](CLI::App& sub) {
       auto a = std::make_shared<LikelihoodArgs>();
       sub.add_option("--truth", a->dataset, "data set directory with the truth")->required();
       sub.add_option("--ranges", a->ranges, "ranges file from `evgrid stereo` of it (.evr)")
           ->required();
       sub.add_option("--views", a->views,
                      "judge only these views: indices, ranges a-b or ids (default: all in "
                      "the ranges file)");
       sub.add_option("--model", a->model_path, "sensor model JSON (default: the built-in one)");
       sub.add_option("--fit", a->fit,
                      "fit these by the least mean log loss: noise_sigma_grey (0.25-20), "
                      "gross_error_probability (0-0.9), gross_error_uniqueness (0.01-20)")
           ->delimiter(',');
       sub.add_option("--save-model", a->save_model, "write the fitted model here (JSON)");
       sub.add_option("--bins", a->bins, "reliability-diagram bins")->capture_default_str();
       sub.add_option("--json", a->json_out, "write the calibration (and fit) as JSON here");
       sub.add_option("--plot", a->plot, "draw the reliability diagram here (PNG; needs --json)");
       sub.callback([a] { run(*a); });
     }}};

}  // namespace
}  // namespace evg::app
