// Fitting one parameter of the posterior by its log loss, and the calibration's JSON and table.
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>

#include "evg/core/error.hpp"
#include "evg/metrics/likelihood_calibration.hpp"

namespace evg::metrics {
namespace {

nlohmann::json bins_json(const std::vector<ReliabilityBin>& bins) {
  nlohmann::json j = nlohmann::json::array();
  for (const ReliabilityBin& b : bins)
    j.push_back({{"lower", b.lower},
                 {"upper", b.upper},
                 {"count", b.count},
                 {"mean_predicted", b.mean_predicted},
                 {"frequency", b.frequency}});
  return j;
}

}  // namespace

LikelihoodFit fit_likelihood(const io::RangesFile& ranges, const TrueHypotheses& truths,
                             const PosteriorWith& posterior_with,
                             const std::vector<FitParameter>& parameters, int scan_points) {
  if (parameters.empty())
    throw InputError("likelihood fit", 0, "parameters", "name at least one to fit");
  for (const FitParameter& p : parameters)
    if (!(p.lower <= p.start && p.start <= p.upper && p.lower < p.upper && std::isfinite(p.upper) &&
          (!p.log_scale || p.lower > 0)))
      throw InputError("likelihood fit", 0, p.name,
                       "needs lower <= start <= upper, lower < upper (and lower > 0 in log scale)");
  if (scan_points < 3 || scan_points > 1000)
    throw InputError("likelihood fit", 0, "scan_points", "must be in 3..1000");
  // The search runs in log space for log-scale parameters: sigma 0.5 to 5 is as far as 5 to 50.
  auto to_search = [&](std::size_t i, double v) {
    return parameters[i].log_scale ? std::log(v) : v;
  };
  auto from_search = [&](std::size_t i, double x) {
    return parameters[i].log_scale ? std::exp(x) : x;
  };
  LikelihoodFit fit;
  auto loss = [&](const std::vector<double>& values) {
    ++fit.evaluations;
    return measure_likelihood(ranges, truths, posterior_with(values)).mean_log_loss;
  };
  std::vector<double> values;
  for (const FitParameter& p : parameters) values.push_back(p.start);
  const double a = to_search(0, parameters[0].lower), b = to_search(0, parameters[0].upper);
  std::size_t best = 0;
  for (int i = 0; i < scan_points; ++i) {
    values[0] = from_search(0, a + (b - a) * i / (scan_points - 1));
    fit.scan.push_back({values[0], loss(values)});
    if (fit.scan.back().mean_log_loss < fit.scan[best].mean_log_loss) best = fit.scan.size() - 1;
  }
  values[0] = fit.scan[best].value;
  fit.values = values;
  fit.mean_log_loss = fit.scan[best].mean_log_loss;
  const std::size_t n = parameters.size();
  nlopt::opt opt(n == 1 ? nlopt::LN_NELDERMEAD : nlopt::LN_BOBYQA, unsigned(n));
  std::vector<double> lo(n), hi(n), x(n), step(n);
  for (std::size_t i = 0; i < n; ++i) {
    lo[i] = to_search(i, parameters[i].lower);
    hi[i] = to_search(i, parameters[i].upper);
    x[i] = to_search(i, values[i]);
    step[i] = 0.1 * (hi[i] - lo[i]);
  }
  step[0] = (b - a) / (scan_points - 1);  // the scan's spacing brackets the first parameter
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_initial_step(step);
  opt.set_xtol_abs(1e-3);
  opt.set_maxeval(60 * int(n));
  std::function<double(const double*)> objective = [&](const double* xs) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = from_search(i, xs[i]);
    return loss(v);
  };
  opt.set_min_objective(
      [](unsigned, const double* xs, double*, void* data) {
        return (*static_cast<std::function<double(const double*)>*>(data))(xs);
      },
      &objective);
  double f = fit.mean_log_loss;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    // A roundoff stop: x and f still hold the best point it reached.
  }
  if (f < fit.mean_log_loss) {
    for (std::size_t i = 0; i < n; ++i) fit.values[i] = from_search(i, x[i]);
    fit.mean_log_loss = f;
  }
  return fit;
}

std::string likelihood_calibration_json(const LikelihoodCalibration& c) {
  nlohmann::json j;
  j["format"] = "evgrid-likelihood-calibration";
  j["schema_version"] = 1;
  j["features"] = c.features;
  j["calibration_error"] = c.calibration_error;
  j["top_calibration_error"] = c.top_calibration_error;
  j["top_accuracy"] = c.top_accuracy;
  j["top_within_one"] = c.top_within_one;
  j["mean_confidence"] = c.mean_confidence;
  j["mean_log_loss"] = c.mean_log_loss;
  j["mean_true_probability"] = c.mean_true_probability;
  j["bins"] = bins_json(c.bins);
  j["top_bins"] = bins_json(c.top_bins);
  return j.dump(2) + "\n";
}

std::string format_likelihood_calibration(const LikelihoodCalibration& c) {
  std::string out;
  char line[400];
  std::snprintf(line, sizeof line,
                "features %zu: top hypothesis true %.1f%% (within one hypothesis %.1f%%) at mean "
                "confidence %.1f%%\n"
                "calibration error %.4f (all hypotheses), %.4f (top hypothesis); "
                "mean log loss %.3f, mean P(true) %.3f\n",
                c.features, 100 * c.top_accuracy, 100 * c.top_within_one, 100 * c.mean_confidence,
                c.calibration_error, c.top_calibration_error, c.mean_log_loss,
                c.mean_true_probability);
  out += line;
  out += "  predicted      hypotheses  mean predicted  frequency  |  top: count  mean  frequency\n";
  for (std::size_t b = 0; b < c.bins.size(); ++b) {
    const ReliabilityBin& a = c.bins[b];
    const ReliabilityBin& t = c.top_bins[b];
    std::snprintf(line, sizeof line, "  [%.2f, %.2f) %12zu  %14.4f  %9.4f  | %11zu  %.3f  %9.4f\n",
                  a.lower, a.upper, a.count, a.mean_predicted, a.frequency, t.count,
                  t.mean_predicted, t.frequency);
    out += line;
  }
  return out;
}

}  // namespace evg::metrics
