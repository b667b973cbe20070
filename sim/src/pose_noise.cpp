#include "evg/sim/pose_noise.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>

#include "evg/core/error.hpp"
#include "evg/sim/simulate_random.hpp"

namespace evg::sim {
namespace {

const char* const kSpecFile = "--pose-noise";

struct Amount {
  double value = 0.0;
  bool is_angle = false;
};

[[noreturn]] void bad_spec(const std::string& key, const std::string& spec,
                           const std::string& why) {
  throw InputError(
      kSpecFile, 0, key,
      why + " in '" + spec + "' (expected e.g. jitter=0.01m,0.5deg,drift=0.002m,0.1deg, or none)");
}

/// "0.01m" -> 0.01 (length); "0.5deg" -> 0.0087 (angle). Units are required.
Amount parse_amount(const std::string& text, const std::string& key, const std::string& spec) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v)) bad_spec(key, spec, "'" + text + "' is not a number");
  const std::string unit(end);
  static const std::map<std::string, Amount> units = {{"m", {1.0, false}},
                                                      {"cm", {0.01, false}},
                                                      {"mm", {0.001, false}},
                                                      {"deg", {kPi / 180.0, true}},
                                                      {"rad", {1.0, true}}};
  const auto it = units.find(unit);
  if (it == units.end())
    bad_spec(key, spec, "'" + text + "' needs a unit: m, cm, mm (length) or deg, rad (angle)");
  if (v < 0) bad_spec(key, spec, "'" + text + "' is negative");
  return {v * it->second.value, it->second.is_angle};
}

/// Assigns one amount to its field of `key`, each field at most once.
void assign(io::PoseNoise& n, const std::string& key, const Amount& a, std::map<double*, bool>& set,
            const std::string& spec) {
  double* field = nullptr;
  if (key == "jitter") field = a.is_angle ? &n.jitter_rad : &n.jitter_m;
  if (key == "drift") field = a.is_angle ? &n.drift_rad_per_stop : &n.drift_m_per_stop;
  if (key == "stop") field = a.is_angle ? &n.stop_rad : &n.stop_m;
  if (!field) bad_spec(key, spec, "unknown term '" + key + "' (terms: jitter, drift, stop)");
  if (set[field])
    bad_spec(key, spec, std::string("gives the ") + (a.is_angle ? "angle" : "length") + " twice");
  set[field] = true;
  *field = a.value;
}

}  // namespace

io::PoseNoise parse_pose_noise(const std::string& spec) {
  io::PoseNoise noise;
  if (spec == "none" || spec == "0") return noise;
  if (spec.empty()) bad_spec("", spec, "empty spec");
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
    if (key.empty()) bad_spec(token, spec, "'" + token + "' comes before any term=");
    if (token.empty()) bad_spec(key, spec, "empty value");
    assign(noise, key, parse_amount(token, key, spec), set, spec);
  }
  if (spec.back() == ',') bad_spec(key, spec, "trailing comma");
  validate_pose_noise(noise);
  return noise;
}

std::string format_pose_noise(const io::PoseNoise& n) {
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

void validate_pose_noise(const io::PoseNoise& n, const std::string& where) {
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

std::vector<Pose> reported_poses(const std::vector<PlannedView>& views, const io::PoseNoise& n,
                                 std::uint64_t seed) {
  validate_pose_noise(n);
  std::vector<Pose> reported;
  reported.reserve(views.size());
  Vec3 drift_t = Vec3::Zero();             // accumulated world-frame position error [m]
  double drift_yaw = 0.0;                  // accumulated heading error [rad]
  int drift_stop = 0;                      // the stop the accumulated error belongs to
  std::vector<std::size_t> first_of_stop;  // index of each stop's first ground view
  for (std::size_t i = 0; i < views.size(); ++i) {
    const PlannedView& v = views[i];
    if (v.kind == io::ViewKind::kOverhead) {
      reported.push_back(v.T_world_rig);
      continue;
    }
    if (v.kind == io::ViewKind::kTraining) {  // rides the rig: its stop's first view's pose
      if (v.stop < 0 || std::size_t(v.stop) >= first_of_stop.size())
        throw std::logic_error("reported_poses: training view " + v.id + " of no earlier stop");
      reported.push_back(reported[first_of_stop[std::size_t(v.stop)]]);
      continue;
    }
    if (std::size_t(v.stop) >= first_of_stop.size()) first_of_stop.resize(v.stop + 1, i);
    for (; drift_stop < v.stop; ++drift_stop) {  // one walk step per stop, seeded by the stop
      SeededStream step(derive_seed(seed, {kStreamDrift, std::uint64_t(drift_stop + 1)}));
      drift_t.x() += n.drift_m_per_stop * step.normal();
      drift_t.y() += n.drift_m_per_stop * step.normal();
      drift_yaw += n.drift_rad_per_stop * step.normal();
    }
    Pose T = v.T_world_rig;
    T.linear() = Eigen::AngleAxisd(drift_yaw, Vec3::UnitZ()).toRotationMatrix() * T.linear();
    T.translation() += drift_t;
    if (n.stop_m > 0 || n.stop_rad > 0) {  // one error per stop, the same for all its views
      SeededStream stop(derive_seed(seed, {kStreamStopError, std::uint64_t(v.stop)}));
      Vec3 dt, w;
      for (int a = 0; a < 3; ++a) dt[a] = n.stop_m * stop.normal();
      for (int a = 0; a < 3; ++a) w[a] = n.stop_rad * stop.normal();
      if (w.norm() > 0)
        T.linear() = Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix() * T.linear();
      T.translation() += dt;
    }
    SeededStream jitter(derive_seed(seed, {kStreamJitter, i}));
    Vec3 dt, drot;
    for (int a = 0; a < 3; ++a) dt[a] = n.jitter_m * jitter.normal();
    for (int a = 0; a < 3; ++a) drot[a] = n.jitter_rad * jitter.normal();
    reported.push_back(perturb(T, dt, drot));
  }
  return reported;
}

}  // namespace evg::sim
