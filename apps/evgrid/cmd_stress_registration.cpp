// evgrid stress-registration: per stop, that stop's partial map against the working map of all
// other stops, displaced by seeded errors of growing size and registered back; a JSON table of
// the convergence basin, the errors and the time, and a plot (docs/registration.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "calibration_option.hpp"
#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/io/ranges_io.hpp"
#include "evg/io/staged_output.hpp"
#include "evg/map/map_builder.hpp"
#include "evg/map/stereo_hits.hpp"
#include "evg/register/plane_target.hpp"
#include "evg/register/register.hpp"
#include "output_guard.hpp"
#include "plot_script.hpp"
#include "registration_report.hpp"
#include "terminal.hpp"

#ifndef EVG_PLOT_REGISTRATION
#define EVG_PLOT_REGISTRATION "scripts/plot-registration"
#endif

namespace evg::app {
namespace {

constexpr double kSuccessMetres = 0.005;  // worst-case cell displacement for a success [m]
constexpr double kRadiusMetres = 5.0;     // cells within this of the rig are judged [m]
constexpr double kRad = M_PI / 180.0;

struct StressArgs {
  std::string dataset, calibration, ranges, out = "stress-registration", stops, residual;
  std::string samples_from = "evidence";
  bool keep_maps = false;
  int trials = 3;
  std::uint64_t seed = 1;
  bool quick = false;
  std::size_t samples = mapper::RegisterParams{}.samples;
  float normalise = mapper::RegisterParams{}.normalised_log_odds;
};

// The sizes of the injected errors: translation [m] and rotation [rad], paired per level.
struct Level {
  double translation_m, rotation_rad;
};

std::vector<Level> levels(bool quick) {
  const std::vector<double> t_cm =
      quick ? std::vector<double>{0, 5, 10, 20, 30} : std::vector<double>{0, 2, 5, 10, 15, 20, 30};
  std::vector<Level> out;
  for (double t : t_cm) out.push_back({t / 100.0, t / 2.0 * kRad});  // 30 cm pairs with 15 deg
  return out;
}

enum class Family { kCombined, kTranslation, kRotation, kAxisRotation };
const char* family_name(Family f) {
  switch (f) {
    case Family::kCombined:
      return "translation+rotation";
    case Family::kTranslation:
      return "translation";
    case Family::kRotation:
      return "rotation";
    case Family::kAxisRotation:
      return "rotation about the hallway axis";
  }
  return "?";
}
const Family kFamilies[] = {Family::kCombined, Family::kTranslation, Family::kRotation,
                            Family::kAxisRotation};

// splitmix64 draws, one stream per (seed, stop, family, level, trial): no thread dependence.
struct Draw {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  Vec3 direction() {  // uniform on the sphere
    const double z = 2 * uniform() - 1, phi = 2 * M_PI * uniform(), r = std::sqrt(1 - z * z);
    return {r * std::cos(phi), r * std::sin(phi), z};
  }
};

// The displacement of the partial map: turn about the rig, then shift.
Pose displacement(Family f, const Level& l, const Vec3& rig, const Vec3& axis, Draw& d) {
  const bool turn = f != Family::kTranslation,
             shift = f == Family::kCombined || f == Family::kTranslation;
  Vec3 w = Vec3::Zero();
  if (turn)
    w = (f == Family::kAxisRotation ? axis * (d.uniform() < 0.5 ? -1 : 1) : d.direction()) *
        l.rotation_rad;
  const Vec3 t = shift ? Vec3(d.direction() * l.translation_m) : Vec3::Zero();
  Pose R = Pose::Identity();
  if (w.norm() > 0) R.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  return Eigen::Translation3d(rig + t) * R * Eigen::Translation3d(-rig);
}

// A pose as its 3 x 4 matrix, row by row (rotation | translation), for peers to read back.
nlohmann::json pose_rows(const Pose& T) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return rows;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::size_t(std::ceil(q * double(v.size()))) - (q > 0 ? 1 : 0);
  return v[std::min(i, v.size() - 1)];
}

struct Trial {
  int stop = 0, level = 0, trial = 0;
  Family family = Family::kCombined;
  double injected_m = 0, injected_deg = 0, injected_worst_m = 0;
  double translation_error_m = 0, rotation_error_deg = 0, worst_m = 0, seconds = 0;
  double worst_from_undisplaced_m = 0;  // against the registration started at the truth
  Pose injected = Pose::Identity();     // the first guess T_working_partial (the truth: identity)
  int iterations = 0;
  bool converged = false, weak = false, success = false, same_minimum = false;
  std::string weak_names;
};

struct Stop {
  int stop = 0;
  std::vector<std::size_t> views;
  Vec3 rig = Vec3::Zero();
  std::size_t judged_cells = 0, samples = 0;
  double map_seconds = 0, prepare_seconds = 0, pyramid_seconds = 0;
  std::string weak_at_truth;
  // The registration started at the truth: where the objective's minimum lies (its bias).
  double undisplaced_worst_m = 0, undisplaced_translation_m = 0, undisplaced_rotation_deg = 0;
};

std::map<int, std::vector<std::size_t>> views_by_stop(const io::Dataset& d) {
  std::map<int, std::vector<std::size_t>> out;
  for (std::size_t v : mapper::ground_views(d)) out[d.views[v].stop].push_back(v);
  return out;
}

std::vector<int> chosen_stops(const std::map<int, std::vector<std::size_t>>& by_stop,
                              const std::string& list) {
  std::vector<int> out;
  if (list.empty()) {
    for (const auto& [s, v] : by_stop) out.push_back(s);
    return out;
  }
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    int s = -1;
    try {
      s = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !by_stop.count(s))
      throw InputError("", 0, "--stops", "'" + item + "' is not a stop of the data set");
    out.push_back(s);
  }
  return out;
}

nlohmann::json summary_json(const std::vector<Trial>& trials, const std::vector<Level>& lv) {
  nlohmann::json rows = nlohmann::json::array();
  for (Family f : kFamilies)
    for (std::size_t l = 0; l < lv.size(); ++l) {
      std::vector<double> te, re, we, wu, secs;
      int n = 0, weak = 0, ok = 0, same = 0;
      for (const Trial& t : trials) {
        if (t.family != f || t.level != int(l)) continue;
        ++n;
        secs.push_back(t.seconds);
        if (t.weak) {
          ++weak;
          continue;
        }
        ok += t.success;
        same += t.same_minimum;
        wu.push_back(t.worst_from_undisplaced_m * 1e3);
        te.push_back(t.translation_error_m * 1e3);
        re.push_back(t.rotation_error_deg);
        we.push_back(t.worst_m * 1e3);
      }
      if (n == 0) continue;
      const int judged = n - weak;
      auto pct = [](const std::vector<double>& v) {
        return nlohmann::json{
            {"p50", percentile(v, 0.5)}, {"p90", percentile(v, 0.9)}, {"max", percentile(v, 1.0)}};
      };
      rows.push_back(
          {{"family", family_name(f)},
           {"level", l},
           {"injected_translation_m",
            f == Family::kRotation || f == Family::kAxisRotation ? 0.0 : lv[l].translation_m},
           {"injected_rotation_deg", f == Family::kTranslation ? 0.0 : lv[l].rotation_rad / kRad},
           {"trials", n},
           {"weak", weak},
           {"successes", ok},
           {"success_rate", judged > 0 ? double(ok) / judged : NAN},
           {"same_minimum", same},
           {"same_minimum_rate", judged > 0 ? double(same) / judged : NAN},
           {"worst_from_undisplaced_mm", pct(wu)},
           {"translation_error_mm", pct(te)},
           {"rotation_error_deg", pct(re)},
           {"worst_displacement_mm", pct(we)},
           {"seconds", pct(secs)}});
    }
  return rows;
}

void print_table(const nlohmann::json& rows) {
  std::printf("%-32s %6s %6s %4s %4s %7s %7s %10s %10s %10s %7s\n", "family", "t cm", "r deg", "n",
              "weak", "success", "same", "worst p50", "worst p90", "t err p50", "ms p50");
  for (const auto& r : rows) {
    auto num = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
    std::printf(
        "%-32s %6.1f %6.1f %4d %4d %6.0f%% %6.0f%% %8.2fmm %8.2fmm %8.2fmm %7.1f\n",
        r["family"].get<std::string>().c_str(), 100 * r["injected_translation_m"].get<double>(),
        r["injected_rotation_deg"].get<double>(), r["trials"].get<int>(), r["weak"].get<int>(),
        100 * num(r["success_rate"]), 100 * num(r["same_minimum_rate"]),
        num(r["worst_displacement_mm"]["p50"]), num(r["worst_displacement_mm"]["p90"]),
        num(r["translation_error_mm"]["p50"]), 1e3 * num(r["seconds"]["p50"]));
  }
  std::printf(
      "success: worst-case cell displacement within 5 m at most 5 mm against the truth; "
      "same: within 5 mm of the registration started at the truth\n");
}

void run_stress(const StressArgs& a) {
  refuse_outputs_over_inputs(
      {{"--out", a.out}},
      {{"dataset", a.dataset}, {"--calibration", a.calibration}, {"--ranges", a.ranges}});
  if (a.trials < 1) throw InputError("", 0, "--trials", "must be at least 1");
  mapper::RegisterParams params;
  params.samples = a.samples;
  params.normalised_log_odds = a.normalise;
  const bool from_hits = parse_samples_from(a.samples_from);
  params.residual = parse_residual(a.residual, from_hits);
  params.validate("--samples");
  const io::Dataset dataset = read_dataset_calibrated(a.dataset, a.calibration);
  const auto by_stop = views_by_stop(dataset);
  if (by_stop.size() < 2)
    throw InputError(a.dataset, 0, "stops",
                     "needs at least two stops (one partial, the rest working)");
  const std::vector<int> stops = chosen_stops(by_stop, a.stops);
  const std::vector<Level> lv = levels(a.quick);
  const int trials = a.quick ? 1 : a.trials;

  // Each ground view is ranged once (or read from `evgrid stereo`'s file).
  const std::vector<std::size_t> ground = mapper::ground_views(dataset);
  std::map<std::size_t, ViewRanges> ranges;
  auto start = std::chrono::steady_clock::now();
  if (!a.ranges.empty()) {
    std::vector<std::string> ids;
    for (std::size_t v : ground) ids.push_back(dataset.views[v].id);
    io::RangesFile file = io::read_ranges(a.ranges);
    std::vector<ViewRanges> taken = io::take_views(file, ids, a.ranges, "--ranges");
    for (std::size_t i = 0; i < ground.size(); ++i) ranges[ground[i]] = std::move(taken[i]);
  } else {
    const mapper::ViewRanger ranger = mapper::stereo_view_ranger(dataset.rig, {});
    const ProgressFn progress = progress_printer();
    for (std::size_t i = 0; i < ground.size(); ++i) {
      ranges[ground[i]] = ranger(dataset, ground[i]);
      progress("stereo", i + 1, ground.size());
    }
  }
  const double stereo_s = seconds_since(start);

  std::vector<Vec3> stop_position;
  for (const auto& [s, views] : by_stop) {
    Vec3 c = Vec3::Zero();
    for (std::size_t v : views) c += dataset.views[v].T_world_rig.translation();
    stop_position.push_back(c / double(views.size()));
  }
  Vec3 axis = stop_position.back() - stop_position.front();
  axis.z() = 0;
  axis = axis.norm() > 0 ? axis.normalized() : Vec3::UnitX();

  const mapper::SensorModel model;
  const mapper::MapOptions options;
  // On the hits, each view's hits are found once; each stop gathers its own and the others'.
  std::map<std::size_t, std::vector<Vec3>> hits_of_view;
  if (from_hits)
    for (std::size_t v : ground)
      hits_of_view[v] = mapper::stereo_hits({ranges.at(v)}, dataset.grid, model);
  std::vector<Stop> stop_info;
  std::vector<Trial> all;
  for (int s : stops) {
    Stop info;
    info.stop = s;
    info.views = by_stop.at(s);
    std::vector<ViewRanges> mine, others;
    std::vector<Vec3> my_hits, other_hits;
    for (std::size_t v : ground) {
      const bool own = dataset.views[v].stop == s;
      (own ? mine : others).push_back(ranges.at(v));
      if (from_hits) {
        const std::vector<Vec3>& h = hits_of_view.at(v);
        std::vector<Vec3>& into = own ? my_hits : other_hits;
        into.insert(into.end(), h.begin(), h.end());
      }
    }
    start = std::chrono::steady_clock::now();
    const DenseGrid<float> partial =
        mapper::build_map_from_ranges(dataset.grid, dataset.rig, mine, model, options);
    // On the hits the working evidence map is needed only to be kept.
    const DenseGrid<float> working =
        from_hits && !a.keep_maps
            ? DenseGrid<float>(GridSpec{{1, 1, 1}, dataset.grid.cell_size, dataset.grid.origin})
            : mapper::build_map_from_ranges(dataset.grid, dataset.rig, others, model, options);
    info.map_seconds = seconds_since(start);
    if (a.keep_maps) {
      io::make_output_directories(a.out);
      io::write_grid(a.out + "/stop" + std::to_string(s) + ".evg", partial);
      io::write_grid(a.out + "/stop" + std::to_string(s) + "-others.evg", working);
    }
    for (std::size_t v : info.views) info.rig += dataset.views[v].T_world_rig.translation();
    info.rig /= double(info.views.size());
    const std::vector<Vec3> judged =
        mapper::occupied_cells_within(partial, info.rig, kRadiusMetres, params.occupied_log_odds);
    info.judged_cells = judged.size();
    start = std::chrono::steady_clock::now();
    const mapper::PartialSamples samples =
        from_hits ? mapper::prepare_hit_samples(my_hits, dataset.grid, params)
                  : mapper::prepare_samples(partial, params);
    info.prepare_seconds = seconds_since(start);
    info.samples = samples.points.size();
    start = std::chrono::steady_clock::now();
    const bool planes = params.residual == mapper::Residual::kPointToPlane;
    const mapper::RegistrationTarget target =
        from_hits ? mapper::RegistrationTarget(mapper::hit_map(dataset.grid, other_hits), params)
                  : mapper::RegistrationTarget(working, params);
    // Point to plane: the hit map brings each trial into the planes' basin (register.hpp).
    const mapper::PlaneTarget plane_target(planes ? other_hits : std::vector<Vec3>{}, dataset.grid,
                                           params.levels);
    info.pyramid_seconds = seconds_since(start);
    auto registered = [&](const Pose& init) {
      return planes ? mapper::register_samples(target, plane_target, samples, init, params)
                    : mapper::register_samples(target, samples, init, params);
    };
    if (samples.points.size() < 6) {
      std::fprintf(stderr, "stop %d: %zu occupied cells, skipped\n", s, samples.points.size());
      continue;
    }
    const mapper::RegisterResult at_truth = registered(Pose::Identity());
    info.weak_at_truth = weak_text(at_truth);
    info.undisplaced_worst_m =
        mapper::worst_displacement(at_truth.T_working_partial, Pose::Identity(), judged);
    info.undisplaced_translation_m = (at_truth.T_working_partial * info.rig - info.rig).norm();
    info.undisplaced_rotation_deg = rotation_angle(at_truth.T_working_partial.linear()) / kRad;
    for (Family f : kFamilies)
      for (std::size_t l = 0; l < lv.size(); ++l)
        for (int k = 0; k < trials; ++k) {
          Draw draw{a.seed * 0x100000001b3ull + std::uint64_t(s) * 1000003 +
                    std::uint64_t(f) * 10007 + l * 101 + std::uint64_t(k)};
          const Pose E = displacement(f, lv[l], info.rig, axis, draw);
          const mapper::RegisterResult r = registered(E);
          Trial t;
          t.stop = s;
          t.level = int(l);
          t.trial = k;
          t.family = f;
          t.injected = E;
          t.injected_m = (E * info.rig - info.rig).norm();
          t.injected_deg = rotation_angle(E.linear()) / kRad;
          t.injected_worst_m = mapper::worst_displacement(E, Pose::Identity(), judged);
          t.translation_error_m = (r.T_working_partial * info.rig - info.rig).norm();
          t.rotation_error_deg = rotation_angle(r.T_working_partial.linear()) / kRad;
          t.worst_m = mapper::worst_displacement(r.T_working_partial, Pose::Identity(), judged);
          t.seconds = r.seconds;
          t.iterations = r.iterations;
          t.converged = r.converged;
          t.weak = !r.weak.empty();
          t.weak_names = weak_text(r);
          t.success = t.worst_m <= kSuccessMetres;
          t.worst_from_undisplaced_m =
              mapper::worst_displacement(r.T_working_partial, at_truth.T_working_partial, judged);
          t.same_minimum = t.worst_from_undisplaced_m <= kSuccessMetres;
          all.push_back(t);
        }
    stop_info.push_back(info);
    std::fprintf(stderr,
                 "stop %d: %zu views, %zu samples, %zu cells within %.0f m; from the truth: "
                 "worst %.1f mm, rig %.1f mm, %.3f deg, weak %s\n",
                 s, info.views.size(), info.samples, info.judged_cells, kRadiusMetres,
                 1e3 * info.undisplaced_worst_m, 1e3 * info.undisplaced_translation_m,
                 info.undisplaced_rotation_deg, info.weak_at_truth.c_str());
  }

  nlohmann::json j;
  j["dataset"] = a.dataset;
  j["seed"] = a.seed;
  j["quick"] = a.quick;
  j["trials_per_level"] = trials;
  j["samples"] = params.samples;
  j["residual"] = residual_name(params.residual);
  j["samples_from"] = a.samples_from;
  j["normalised_log_odds"] = params.normalised_log_odds;
  j["occupied_log_odds"] = params.occupied_log_odds;
  j["success_worst_displacement_m"] = kSuccessMetres;
  j["judged_radius_m"] = kRadiusMetres;
  j["hallway_axis"] = {axis.x(), axis.y(), axis.z()};
  j["stereo_seconds"] = stereo_s;
  j["stops"] = nlohmann::json::array();
  for (const Stop& s : stop_info)
    j["stops"].push_back({{"stop", s.stop},
                          {"views", s.views.size()},
                          {"rig_m", {s.rig.x(), s.rig.y(), s.rig.z()}},
                          {"samples", s.samples},
                          {"judged_cells", s.judged_cells},
                          {"map_seconds", s.map_seconds},
                          {"prepare_seconds", s.prepare_seconds},
                          {"pyramid_seconds", s.pyramid_seconds},
                          {"weak_at_truth", s.weak_at_truth},
                          {"undisplaced_worst_displacement_m", s.undisplaced_worst_m},
                          {"undisplaced_translation_error_m", s.undisplaced_translation_m},
                          {"undisplaced_rotation_error_deg", s.undisplaced_rotation_deg}});
  j["trials"] = nlohmann::json::array();
  for (const Trial& t : all)
    j["trials"].push_back({{"stop", t.stop},
                           {"family", family_name(t.family)},
                           {"level", t.level},
                           {"trial", t.trial},
                           {"injected_m", t.injected_m},
                           {"injected_deg", t.injected_deg},
                           {"injected_worst_m", t.injected_worst_m},
                           {"injected_pose", pose_rows(t.injected)},
                           {"translation_error_m", t.translation_error_m},
                           {"rotation_error_deg", t.rotation_error_deg},
                           {"worst_displacement_m", t.worst_m},
                           {"seconds", t.seconds},
                           {"iterations", t.iterations},
                           {"converged", t.converged},
                           {"weak", t.weak},
                           {"weak_directions", t.weak_names},
                           {"success", t.success},
                           {"worst_from_undisplaced_m", t.worst_from_undisplaced_m},
                           {"same_minimum", t.same_minimum}});
  const nlohmann::json rows = summary_json(all, lv);
  j["summary"] = rows;
  std::vector<double> secs;
  for (const Trial& t : all) secs.push_back(t.seconds);
  j["seconds_per_registration"] = {{"p50", percentile(secs, 0.5)},
                                   {"p90", percentile(secs, 0.9)},
                                   {"max", percentile(secs, 1.0)}};
  io::make_output_directories(a.out);
  const std::string json_path = a.out + "/registration.json";
  write_json_file(json_path, j);
  print_table(rows);
  std::printf("%zu registrations, %.1f ms median, %.1f ms p90 (samples %zu); stereo %.1f s\n",
              all.size(), 1e3 * percentile(secs, 0.5), 1e3 * percentile(secs, 0.9), params.samples,
              stereo_s);
  std::printf("wrote %s\n", json_path.c_str());
  plot_with_script(EVG_PLOT_REGISTRATION, json_path, a.out + "/registration.png");
}

const RegisterCommand kStress{
    {"stress-registration",
     "Register each stop's partial map to the other stops' map under injected pose errors",
     [](CLI::App& sub) {
       auto a = std::make_shared<StressArgs>();
       sub.add_option("dataset", a->dataset, "data set directory (without pose noise)")->required();
       add_calibration_option(sub, a->calibration);
       sub.add_option("--ranges", a->ranges,
                      "ranges file from `evgrid stereo` of this data set (default: range the "
                      "ground views here)");
       sub.add_option("--out", a->out, "directory for registration.json and registration.png")
           ->default_val(a->out);
       sub.add_option("--trials", a->trials, "trials per stop, error family and size")
           ->default_val(a->trials);
       sub.add_option("--seed", a->seed, "seed of the injected errors")->default_val(a->seed);
       sub.add_option("--stops", a->stops,
                      "stops to take as partial maps, e.g. 0,6,12 (default: all)");
       sub.add_option("--samples", a->samples, "cells of each partial map scored")
           ->default_val(a->samples);
       sub.add_flag("--quick", a->quick, "5 error sizes, one trial each");
       add_residual_option(sub, a->residual);
       add_normalise_option(sub, a->normalise);
       add_samples_from_option(sub, a->samples_from);
       sub.add_flag("--keep-maps", a->keep_maps,
                    "also write each stop's partial and working maps (stopN.evg, "
                    "stopN-others.evg) to --out");
       sub.callback([a] { run_stress(*a); });
     }}};

}  // namespace
}  // namespace evg::app
