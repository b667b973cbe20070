#pragma once
// What `evgrid register` and `evgrid stress-registration` print and write of a registration.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/register/pose_text.hpp"
#include "evg/register/register.hpp"

namespace evg::app {

inline constexpr double kDegPerRad = 180.0 / M_PI;

/// --residual: "match" (P_partial - P_working) or "one-minus" (1 - P_working, Cartographer's);
/// empty: the default for what is sampled, match on evidence cells and one-minus on stereo hits
/// (docs/registration.md: on the hits, match ends further from the truth).
inline mapper::Residual parse_residual(const std::string& v, bool hits = false) {
  if (v.empty()) return hits ? mapper::Residual::kOneMinusWorking : mapper::Residual::kMatchPartial;
  if (v == "match") return mapper::Residual::kMatchPartial;
  if (v == "one-minus") return mapper::Residual::kOneMinusWorking;
  if (v == "plane") {
    if (!hits) throw InputError("", 0, "--residual", "'plane' needs --samples-from hits");
    return mapper::Residual::kPointToPlane;
  }
  throw InputError("", 0, "--residual", "must be 'match', 'one-minus' or 'plane', got '" + v + "'");
}

inline const char* residual_name(mapper::Residual r) {
  switch (r) {
    case mapper::Residual::kMatchPartial:
      return "match";
    case mapper::Residual::kOneMinusWorking:
      return "one-minus";
    case mapper::Residual::kPointToPlane:
      return "plane";
  }
  return "?";
}

inline void add_residual_option(CLI::App& sub, std::string& residual) {
  sub.add_option("--residual", residual,
                 "match: P_partial - P_working through the same pyramid; one-minus: "
                 "1 - P_working (Cartographer's); plane (with --samples-from hits): each hit's "
                 "distance to the other views' local plane; default: match on evidence, "
                 "one-minus on hits");
}

/// --samples-from: "evidence" (the partial map's occupied cells against the working evidence
/// map) or "hits" (the partial's stereo hits against the working views' hit map); true: hits.
inline bool parse_samples_from(const std::string& v) {
  if (v == "evidence") return false;
  if (v == "hits") return true;
  throw InputError("", 0, "--samples-from", "must be 'evidence' or 'hits', got '" + v + "'");
}

inline void add_samples_from_option(CLI::App& sub, std::string& value) {
  sub.add_option("--samples-from", value,
                 "evidence: the partial map's occupied cells against the working evidence map; "
                 "hits: the partial's stereo hits against the other views' hit map")
      ->default_val(value);
}

/// Writes `j` (indented by `indent`) to `path` atomically. Throws evg::IoError.
inline void write_json_file(const std::string& path, const nlohmann::json& j, int indent = 1) {
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << j.dump(indent) << "\n";
    if (!out) throw IoError(path, "cannot write");
  });
}

/// --normalise: the log-odds each map's median occupied cell is scaled to (0: off).
inline void add_normalise_option(CLI::App& sub, float& value) {
  sub.add_option("--normalise", value,
                 "scale each map's log-odds so the median of its positive cells reads this (0: "
                 "as they are)")
      ->default_val(value);
}

/// "roll" or "x (0.92)": every weak direction, comma-separated; "none" when all are fixed.
inline std::string weak_text(const mapper::RegisterResult& r) {
  if (r.weak.empty()) return "none";
  std::string s;
  char buf[64];
  for (const mapper::WeakDirection& w : r.weak) {
    std::snprintf(buf, sizeof buf, "%s%s (eigenvalue %.2g of the largest)", s.empty() ? "" : ", ",
                  w.name.c_str(), w.ratio);
    s += buf;
  }
  return s;
}

inline nlohmann::json matrix_json(const mapper::Mat6& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < 6; ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

inline nlohmann::json pose_json(const Pose& T) {
  const Vec3 t = T.translation();
  const Vec3 rpy = mapper::roll_pitch_yaw(T.linear()) * kDegPerRad;
  const Eigen::Quaterniond q(T.linear());
  return {{"translation_m", {t.x(), t.y(), t.z()}},
          {"roll_pitch_yaw_deg", {rpy.x(), rpy.y(), rpy.z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

inline nlohmann::json result_json(const mapper::RegisterResult& r) {
  nlohmann::json weak = nlohmann::json::array();
  for (const mapper::WeakDirection& w : r.weak)
    weak.push_back({{"name", w.name},
                    {"ratio", w.ratio},
                    {"axis", {w.axis[0], w.axis[1], w.axis[2], w.axis[3], w.axis[4], w.axis[5]}}});
  const Vec3 c = r.rotation_centre;
  return {
      {"T_working_partial", pose_json(r.T_working_partial)},
      {"converged", r.converged},
      {"iterations", r.iterations},
      {"seconds", r.seconds},
      {"samples", r.samples},
      {"cost_per_sample", r.cost},
      {"step_order", "dx dy dz [m], droll dpitch dyaw [rad] about rotation_centre, working frame"},
      {"rotation_centre_m", {c.x(), c.y(), c.z()}},
      {"information", matrix_json(r.information)},
      {"covariance", matrix_json(r.covariance)},
      {"scaled_eigenvalues",
       {r.eigenvalues[0], r.eigenvalues[1], r.eigenvalues[2], r.eigenvalues[3], r.eigenvalues[4],
        r.eigenvalues[5]}},
      {"weak_directions", weak}};
}

}  // namespace evg::app
