// The learning loop: NLopt (derivative-free, bounded) over the normalised parameters, with
// every evaluation checkpointed and replayed on resume.
#include <algorithm>
#include <cmath>
#include <exception>
#include <nlopt.hpp>

#include "evg/core/error.hpp"
#include "evg/learn/learn.hpp"

namespace evg::mapper {
namespace {

nlopt::algorithm algorithm_of(const std::string& name) {
  if (name == "sbplx") return nlopt::LN_SBPLX;
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  return nlopt::LN_BOBYQA;
}

SensorModel with_values(SensorModel m, const std::vector<LearnedParameter>& params,
                        const std::vector<double>& values) {
  for (std::size_t i = 0; i < params.size(); ++i)
    m.*sensor_parameter_member(params[i].name) = values[i];
  return m;
}

bool same_point(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - b[i]) > 1e-12 * (1.0 + std::abs(a[i]))) return false;
  return true;
}

const char* describe(nlopt::result r) {
  switch (r) {
    case nlopt::MAXEVAL_REACHED:
      return "evaluation budget reached";
    case nlopt::FTOL_REACHED:
      return "score tolerance reached";
    case nlopt::XTOL_REACHED:
      return "parameter tolerance reached";
    case nlopt::STOPVAL_REACHED:
      return "target score reached";
    default:
      return "optimiser finished";
  }
}

/// The state the objective needs: replay queue, history, checkpoint.
struct Loop {
  const LearnData& data;
  const SensorModel& start;
  LearnOptions options;  // a copy: contradiction_above_start sets its reference
  const std::string& checkpoint;
  const LearnObserver& observer;
  std::string inputs;  // criterion_inputs(): what the checkpoint must have been made with
  std::vector<LearnEvaluation> replay{};
  std::size_t replayed = 0;
  bool replaying = true;
  LearnResult result{};
  std::exception_ptr error{};
  bool budget_spent = false;

  double evaluate(const std::vector<double>& unit) {
    std::vector<double> values(unit.size());
    for (std::size_t i = 0; i < unit.size(); ++i) {
      const LearnedParameter& p = options.parameters[i];
      values[i] = p.lower + std::clamp(unit[i], 0.0, 1.0) * (p.upper - p.lower);
    }
    return evaluate_values(values);
  }

  // The start model is evaluated before the optimiser runs; when the optimiser asks for it
  // again (its own first point, unless it moved it off a bound), its score is reused.
  double evaluate_values(const std::vector<double>& values) {
    if (!result.history.empty() && same_point(values, result.history.front().values))
      return result.history.front().criterion.score;
    if (result.history.size() >= std::size_t(options.max_evals)) {
      budget_spent = true;
      throw nlopt::forced_stop();
    }
    LearnEvaluation e;
    const bool resumed =
        replaying && replayed < replay.size() && same_point(replay[replayed].values, values);
    if (resumed) {
      e = replay[replayed++];
    } else {
      replaying = false;  // the optimiser left the recorded path: evaluate from here on
      e.values = values;
      const SensorModel model = with_values(start, options.parameters, values);
      if (result.history.empty() && options.contradiction_above_start) {
        LearnOptions unpriced = options;  // the start sets the reference: its own term is 0
        unpriced.contradiction_penalty = 0;
        e.criterion = evaluate_criterion(data, model, unpriced);
      } else {
        e.criterion = evaluate_criterion(data, model, options);
      }
    }
    if (result.history.empty() && options.contradiction_above_start)
      options.contradiction_reference = e.criterion.contradicted_fraction;
    result.history.push_back(e);
    if (resumed) ++result.resumed;
    if (result.history.size() == 1 || e.criterion.score < result.best_evaluation.criterion.score)
      result.best_evaluation = e;
    if (!resumed && !checkpoint.empty())
      write_learn_checkpoint(checkpoint, options.parameters, result.history, inputs);
    if (observer) observer(e, result.history.size() - 1, resumed);
    return e.criterion.score;
  }
};

}  // namespace

LearnResult learn_sensor_model(const LearnData& data, const SensorModel& start,
                               const LearnOptions& options, const std::string& checkpoint_path,
                               bool resume, const LearnObserver& observer) {
  options.validate();
  start.validate("start model");
  Loop loop{data, start, options, checkpoint_path, observer, criterion_inputs(data, options)};
  if (resume && !checkpoint_path.empty())
    loop.replay = read_learn_checkpoint(checkpoint_path, options.parameters, loop.inputs);
  const std::size_t n = options.parameters.size();
  nlopt::opt opt(algorithm_of(options.algorithm), unsigned(n));
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_maxeval(options.max_evals + 1);  // evaluate_values() keeps the budget; +1: the start
  opt.set_xtol_rel(1e-4);
  opt.set_initial_step(options.initial_step);
  opt.set_min_objective(
      [](unsigned, const double* x, double*, void* self) {
        Loop& l = *static_cast<Loop*>(self);
        try {
          return l.evaluate(std::vector<double>(x, x + l.options.parameters.size()));
        } catch (const nlopt::forced_stop&) {
          throw;  // the budget is spent: not an error
        } catch (...) {
          l.error = std::current_exception();
          throw nlopt::forced_stop();
        }
      },
      &loop);
  std::vector<double> x(n), values(n);
  for (std::size_t i = 0; i < n; ++i) {  // the start model, clamped into the search box
    const LearnedParameter& p = options.parameters[i];
    values[i] = std::clamp(start.*sensor_parameter_member(p.name), p.lower, p.upper);
    x[i] = (values[i] - p.lower) / (p.upper - p.lower);
  }
  // The first evaluation is the start model itself: BOBYQA moves a first point that lies within
  // its first step of a bound (the hand-set empty_weight and range_sigma_min_m do) before it
  // evaluates it.
  (void)loop.evaluate_values(values);
  double best_score = 0;
  try {
    loop.result.stop_reason = describe(opt.optimize(x, best_score));
  } catch (const nlopt::roundoff_limited&) {
    loop.result.stop_reason = "optimiser limited by round-off";
  } catch (const nlopt::forced_stop&) {
    loop.result.stop_reason = loop.budget_spent ? "evaluation budget reached" : "stopped";
  }
  if (loop.error) std::rethrow_exception(loop.error);
  if (loop.result.history.empty()) throw Error("learning made no evaluation");
  loop.result.best = with_values(start, options.parameters, loop.result.best_evaluation.values);
  return loop.result;
}

}  // namespace evg::mapper
