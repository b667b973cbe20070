#include "evg/evidence/sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/read_limits.hpp"

namespace evg::mapper {
namespace {

using json = nlohmann::json;
constexpr const char* kFormat = "evgrid-sensor-model";
constexpr int kVersion = 1;

// JSON parsers do not keep line numbers: find the key's first quoted occurrence instead.
int line_of_key(const std::string& text, const std::string& key) {
  const auto at = text.find("\"" + key + "\"");
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

void check_range(const std::string& where, const char* key, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream msg;
    msg << "is " << value << "; must lie in [" << lo << ", " << hi << "]";
    throw InputError(where, 0, key, msg.str());
  }
}

}  // namespace

const std::vector<SensorParameter>& sensor_parameters() {
  static const std::vector<SensorParameter> params = {
      {"noise_sigma_grey", &SensorModel::noise_sigma_grey, 0.05, 20.0, "grey levels"},
      {"prior_far_bias", &SensorModel::prior_far_bias, 0.0, 10.0, "1"},
      {"gross_error_probability", &SensorModel::gross_error_probability, 0.0, 0.99, "1"},
      {"gross_error_uniqueness", &SensorModel::gross_error_uniqueness, 0.0, 100.0, "1"},
      {"min_peak_probability", &SensorModel::min_peak_probability, 0.0, 1.0, "1"},
      {"min_uniqueness", &SensorModel::min_uniqueness, 0.0, 10.0, "1"},
      {"range_sigma_px", &SensorModel::range_sigma_px, 0.01, 10.0, "px"},
      {"range_sigma_min_m", &SensorModel::range_sigma_min_m, 0.001, 0.5, "m"},
      {"occupied_sharpness", &SensorModel::occupied_sharpness, 0.0, 3.0, "1"},
      {"occupied_weight", &SensorModel::occupied_weight, 0.0, 10.0, "log-odds"},
      {"empty_weight", &SensorModel::empty_weight, 0.0, 10.0, "log-odds"},
      {"empty_margin_sigmas", &SensorModel::empty_margin_sigmas, 0.0, 6.0, "sigma"},
      {"empty_sharpness", &SensorModel::empty_sharpness, 0.0, 3.0, "1"},
      {"cone_half_width_px", &SensorModel::cone_half_width_px, 0.0, 20.0, "px"},
      {"occupied_lateral_scale", &SensorModel::occupied_lateral_scale, 0.1, 10.0, "1"},
      {"min_half_width_cells", &SensorModel::min_half_width_cells, 0.5, 5.0, "cells"},
      {"empty_min_half_width_cells", &SensorModel::empty_min_half_width_cells, 0.0, 5.0, "cells"},
      {"lateral_edge_cells", &SensorModel::lateral_edge_cells, 0.05, 5.0, "cells"},
      {"min_range_m", &SensorModel::min_range_m, 0.0, 5.0, "m"},
      {"max_range_m", &SensorModel::max_range_m, 0.1, 100.0, "m"},
      {"cell_clamp", &SensorModel::cell_clamp, 0.5, 100.0, "log-odds"},
      {"prior_probe_scale", &SensorModel::prior_probe_scale, 0.0, 20.0, "1/log-odds"},
      {"consistency_free_log_odds", &SensorModel::consistency_free_log_odds, -100.0, 100.0,
       "log-odds"},
      {"consistency_confirm_log_odds", &SensorModel::consistency_confirm_log_odds, -100.0, 100.0,
       "log-odds"},
      {"consistency_occupied_log_odds", &SensorModel::consistency_occupied_log_odds, 0.0, 100.0,
       "log-odds"},
      {"contested_support_log_odds", &SensorModel::contested_support_log_odds, 0.0, 15.0,
       "log-odds"},
  };
  return params;
}

double SensorModel::*sensor_parameter_member(const std::string& name, const std::string& key) {
  for (const SensorParameter& p : sensor_parameters())
    if (p.name == name) return p.member;
  throw InputError(key, 0, name, "not a sensor parameter");
}

void SensorModel::validate(const std::string& where) const {
  for (const auto& p : sensor_parameters())
    check_range(where, p.name, this->*p.member, p.lower, p.upper);
  if (histogram_bins < 2 || histogram_bins > 1024)
    throw InputError(where, 0, "histogram_bins",
                     "is " + std::to_string(histogram_bins) + "; must lie in [2, 1024]");
  if (max_range_m <= min_range_m)
    throw InputError(where, 0, "max_range_m", "must exceed min_range_m");
}

std::string sensor_model_to_json(const SensorModel& model) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["histogram_bins"] = model.histogram_bins;
  for (const auto& p : sensor_parameters()) j[p.name] = model.*p.member;
  return j.dump(2) + "\n";
}

SensorModel sensor_model_from_json(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error; out_of_range for 1e999
    throw InputError(file, 0, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(file, 1, "", "must be a JSON object");
  // Types are checked before any value is taken: json::value() throws a type error for a
  // format that is no string, and converting 1e300 to an int is undefined behaviour.
  const auto format = j.find("format");
  if (format == j.end() || !format->is_string() || format->get<std::string>() != kFormat)
    throw InputError(file, line_of_key(text, "format"), "format",
                     std::string("must be '") + kFormat + "'");
  const auto version = j.find("version");
  if (version == j.end() || !version->is_number_integer() ||
      version->get<std::int64_t>() != kVersion)
    throw InputError(file, line_of_key(text, "version"), "version",
                     "must be " + std::to_string(kVersion));
  SensorModel model;
  for (const auto& item : j.items()) {
    // Named references, not a structured binding: C++17 lambdas (clang) cannot capture those.
    const std::string& key = item.key();
    const json& value = item.value();
    const int line = line_of_key(text, key);
    if (key == "format" || key == "version") continue;
    if (key == "histogram_bins") {
      // Range-checked as 64 bits: 2^32 + 10 must not pass as 10.
      if (!value.is_number_integer() || value.get<std::int64_t>() < 2 ||
          value.get<std::int64_t>() > 1024)
        throw InputError(file, line, key, "must be an integer in [2, 1024]");
      model.histogram_bins = int(value.get<std::int64_t>());
      continue;
    }
    const auto& params = sensor_parameters();
    const auto it = std::find_if(params.begin(), params.end(),
                                 [&](const SensorParameter& p) { return key == p.name; });
    if (it == params.end()) throw InputError(file, line, key, "unknown key");
    if (!value.is_number()) throw InputError(file, line, key, "must be a number");
    model.*(it->member) = value.get<double>();
  }
  model.validate(file);
  return model;
}

void save_sensor_model(const std::string& path, const SensorModel& model) {
  model.validate(path);
  const std::string text = sensor_model_to_json(model);
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << text;
    if (!out.flush()) throw IoError(path, "write failed");
  });
}

SensorModel load_sensor_model(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot open sensor model");
  return load_sensor_model_from(in, path);
}

SensorModel load_sensor_model_from(std::istream& in, const std::string& path) {
  io::check_json_size(path, io::remaining_bytes(in, path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return sensor_model_from_json(buffer.str(), path);
}

}  // namespace evg::mapper
