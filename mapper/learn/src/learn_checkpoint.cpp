// The learning checkpoint: every evaluated point with its criterion, as JSON.
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/learn/learn.hpp"

namespace evg::mapper {
namespace {

constexpr const char* kFormat = "evgrid-learn-checkpoint";

nlohmann::json criterion_json(const Criterion& c) {
  return {{"score", c.score},
          {"upper_variance", c.upper_variance},
          {"lower_variance", c.lower_variance},
          {"unknown_fraction", c.unknown_fraction},
          {"miss_fraction", c.miss_fraction},
          {"prediction_error", c.prediction_error},
          {"predicted_fraction", c.predicted_fraction},
          {"prediction_cost", c.prediction_cost},
          {"contradicted_fraction", c.contradicted_fraction},
          {"seconds", c.seconds},
          {"map_seconds", c.map_seconds},
          {"colour_seconds", c.colour_seconds}};
}

double number(const nlohmann::json& j, const char* key, const std::string& path) {
  if (!j.contains(key) || !j[key].is_number())
    throw InputError(path, 0, key, "missing or not a number");
  return j[key].get<double>();
}

LearnEvaluation evaluation_of(const nlohmann::json& e, std::size_t n, const std::string& path) {
  LearnEvaluation out;
  if (!e.contains("values") || !e["values"].is_array() || e["values"].size() != n)
    throw InputError(path, 0, "values", "each evaluation needs " + std::to_string(n) + " values");
  for (const auto& v : e["values"]) {
    if (!v.is_number()) throw InputError(path, 0, "values", "not a number");
    out.values.push_back(v.get<double>());
  }
  Criterion& c = out.criterion;
  c.score = number(e, "score", path);
  c.upper_variance = number(e, "upper_variance", path);
  c.lower_variance = number(e, "lower_variance", path);
  c.unknown_fraction = number(e, "unknown_fraction", path);
  c.miss_fraction = number(e, "miss_fraction", path);
  c.seconds = number(e, "seconds", path);
  // Timing parts came later: optional, so earlier checkpoints still resume.
  if (e.contains("map_seconds")) c.map_seconds = number(e, "map_seconds", path);
  if (e.contains("prediction_error")) c.prediction_error = number(e, "prediction_error", path);
  if (e.contains("predicted_fraction"))
    c.predicted_fraction = number(e, "predicted_fraction", path);
  if (e.contains("prediction_cost")) c.prediction_cost = number(e, "prediction_cost", path);
  if (e.contains("contradicted_fraction"))
    c.contradicted_fraction = number(e, "contradicted_fraction", path);
  if (e.contains("colour_seconds")) c.colour_seconds = number(e, "colour_seconds", path);
  return out;
}

}  // namespace

std::string criterion_inputs(const LearnData& data, const LearnOptions& options) {
  nlohmann::json images = nlohmann::json::array(), ranged = nlohmann::json::array();
  for (const ColourSource& s : data.sources)
    images.push_back(s.view_id + ":" + io::to_string(s.kind));
  for (const ViewRanges& r : data.ranges) ranged.push_back(r.view_id);
  nlohmann::json j = {{"images", images},
                      {"ranged_views", ranged},
                      {"pixel_stride", options.pixel_stride},
                      {"thresholds", {options.thresholds.occupied, options.thresholds.empty}},
                      {"unknown_penalty", options.unknown_penalty},
                      {"miss_penalty", options.miss_penalty},
                      {"prediction_weight", options.prediction_weight},
                      {"prior_probe", options.prior_probe}};
  // Recorded only when on, so that checkpoints from before the term still resume.
  if (options.contradiction_penalty > 0) j["contradiction_penalty"] = options.contradiction_penalty;
  if (options.contradiction_held_out) j["contradiction_held_out"] = true;
  if (options.contradiction_above_start) j["contradiction_above_start"] = true;
  if (options.contradiction_reference > 0)
    j["contradiction_reference"] = options.contradiction_reference;
  return j.dump();
}

void write_learn_checkpoint(const std::string& path, const std::vector<LearnedParameter>& params,
                            const std::vector<LearnEvaluation>& history,
                            const std::string& inputs) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = 1;
  for (const LearnedParameter& p : params)
    j["parameters"].push_back({{"name", p.name}, {"lower", p.lower}, {"upper", p.upper}});
  if (!inputs.empty()) j["criterion_inputs"] = nlohmann::json::parse(inputs);
  j["evaluations"] = nlohmann::json::array();
  for (const LearnEvaluation& e : history) {
    nlohmann::json ej = criterion_json(e.criterion);
    ej["values"] = e.values;
    j["evaluations"].push_back(ej);
  }
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << j.dump(1) << "\n";  // doubles are written with round-trip precision
    if (!out) throw IoError(tmp, "cannot write the checkpoint");
  });
}

std::vector<LearnEvaluation> read_learn_checkpoint(const std::string& path,
                                                   const std::vector<LearnedParameter>& params,
                                                   const std::string& inputs) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot read the checkpoint");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {  // parse_error; out_of_range for 1e999
    throw IoError(path, std::string("corrupt checkpoint: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != kFormat)
    throw InputError(path, 0, "format", std::string("not an ") + kFormat + " file");
  if (j.value("version", 0) != 1) throw InputError(path, 0, "version", "unsupported version");
  const auto& jp = j.at("parameters");
  bool same = jp.is_array() && jp.size() == params.size();
  for (std::size_t i = 0; same && i < params.size(); ++i)
    same = jp[i].value("name", "") == params[i].name &&
           jp[i].value("lower", 0.0) == params[i].lower &&
           jp[i].value("upper", 0.0) == params[i].upper;
  if (!same)
    throw InputError(path, 0, "parameters",
                     "the checkpoint was made with other parameters or ranges; use a new one");
  if (!inputs.empty() && j.contains("criterion_inputs")) {
    const nlohmann::json want = nlohmann::json::parse(inputs);
    const nlohmann::json& have = j["criterion_inputs"];
    const auto refuse = [&](const std::string& key) {
      throw InputError(path, 0, "criterion_inputs." + key,
                       "the checkpoint was made with other " + key +
                           " than this run's; resume with the options it began with, or "
                           "use a new one");
    };
    for (const auto& [key, value] : want.items())
      if (!have.is_object() || !have.contains(key) || have[key] != value) refuse(key);
    // A key recorded only when on (contradiction_penalty) must not be on in one run alone.
    for (const auto& [key, value] : have.items())
      if (!want.contains(key)) refuse(key);
  }
  std::vector<LearnEvaluation> out;
  if (!j.contains("evaluations") || !j["evaluations"].is_array())
    throw InputError(path, 0, "evaluations", "missing");
  for (const auto& e : j["evaluations"]) out.push_back(evaluation_of(e, params.size(), path));
  return out;
}

}  // namespace evg::mapper
