// The pose-noise spec ("jitter=0.01m,0.5deg,drift=0.002m,0.1deg"): how `evgrid simulate
// --pose-noise` states the noise it injects, and how `evgrid map --register --odometry-noise`
// states the noise it expects (docs/simulate.md).
#include "evg/io/pose_noise_spec.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/core/pose.hpp"

namespace evg::io {
namespace {

struct Amount {
  double value = 0.0;
  bool is_angle = false;
};

[[noreturn]] void bad_spec(const std::string& where, const std::string& key,
                           const std::string& spec, const std::string& why) {
  throw InputError(
      where, 0, key,
      why + " in '" + spec + "' (expected e.g. jitter=0.01m,0.5deg,drift=0.002m,0.1deg, or none)");
}

/// "0.01m" -> 0.01 (length); "0.5deg" -> 0.0087 (angle). Units are required.
Amount parse_amount(const std::string& text, const std::string& key, const std::string& spec,
                    const std::string& where) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v))
    bad_spec(where, key, spec, "'" + text + "' is not a number");
  const std::string unit(end);
  static const std::map<std::string, Amount> units = {{"m", {1.0, false}},
                                                      {"cm", {0.01, false}},
                                                      {"mm", {0.001, false}},
                                                      {"deg", {kPi / 180.0, true}},
                                                      {"rad", {1.0, true}}};
  const auto it = units.find(unit);
  if (it == units.end())
    bad_spec(where, key, spec,
             "'" + text + "' needs a unit: m, cm, mm (length) or deg, rad (angle)");
  if (v < 0) bad_spec(where, key, spec, "'" + text + "' is negative");
  return {v * it->second.value, it->second.is_angle};
}

/// Assigns one amount to its field of `key`, each field at most once.
void assign(PoseNoise& n, const std::string& key, const Amount& a, std::map<double*, bool>& set,
            const std::string& spec, const std::string& where) {
  double* field = nullptr;
  if (key == "jitter") field = a.is_angle ? &n.jitter_rad : &n.jitter_m;
  if (key == "drift") field = a.is_angle ? &n.drift_rad_per_stop : &n.drift_m_per_stop;
  if (key == "stop") field = a.is_angle ? &n.stop_rad : &n.stop_m;
  if (!field) bad_spec(where, key, spec, "unknown term '" + key + "' (terms: jitter, drift, stop)");
  if (set[field])
    bad_spec(where, key, spec,
             std::string("gives the ") + (a.is_angle ? "angle" : "length") + " twice");
  set[field] = true;
  *field = a.value;
}

}  // namespace

PoseNoise parse_pose_noise(const std::string& spec, const std::string& where) {
  PoseNoise noise;
  if (spec == "none" || spec == "0") return noise;
  if (spec.empty()) bad_spec(where, "", spec, "empty spec");
  std::map<double*, bool> set;
  std::string key;
  std::stringstream tokens(spec);
  std::string token;
  while (std::getline(tokens, token, ',')) {
    const auto eq = token.find('=');
    if (eq != std::string::npos) {
      key = token.substr(0, eq);
      token = token.substr(eq + 1);
    }
    if (key.empty()) bad_spec(where, token, spec, "'" + token + "' comes before any term=");
    if (token.empty()) bad_spec(where, key, spec, "empty value");
    assign(noise, key, parse_amount(token, key, spec, where), set, spec, where);
  }
  if (spec.back() == ',') bad_spec(where, key, spec, "trailing comma");
  validate_pose_noise(noise, where);
  return noise;
}

std::string format_pose_noise(const PoseNoise& n) {
  if (!n.any()) return "none";
  std::ostringstream s;
  s.precision(17);
  auto term = [&](const char* key, double m, double rad) {
    if (m <= 0 && rad <= 0) return;
    if (s.tellp() > 0) s << ',';
    s << key << '=';
    if (m > 0) s << m << 'm' << (rad > 0 ? "," : "");
    if (rad > 0) s << rad << "rad";
  };
  term("jitter", n.jitter_m, n.jitter_rad);
  term("drift", n.drift_m_per_stop, n.drift_rad_per_stop);
  term("stop", n.stop_m, n.stop_rad);
  return s.str();
}

void validate_pose_noise(const PoseNoise& n, const std::string& where) {
  auto check = [&](const char* key, double v, double max, const char* unit) {
    if (!std::isfinite(v) || v < 0 || v > max)
      throw InputError(
          where, 0, key,
          "must be in [0, " + std::to_string(max) + "] " + unit + ", got " + std::to_string(v));
  };
  check("jitter_m", n.jitter_m, 1.0, "m");
  check("jitter_rad", n.jitter_rad, 0.5, "rad");
  check("drift_m_per_stop", n.drift_m_per_stop, 1.0, "m");
  check("drift_rad_per_stop", n.drift_rad_per_stop, 0.5, "rad");
  check("stop_m", n.stop_m, 1.0, "m");
  check("stop_rad", n.stop_rad, 0.5, "rad");
}

}  // namespace evg::io
