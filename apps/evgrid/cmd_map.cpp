// evgrid map: range every ground view of a data set with the stereo front end (or read the
// ranges `evgrid stereo` wrote) and accumulate the sensor model's evidence cones into a float
// log-odds grid of the data set's shape.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "calibration_option.hpp"
#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/evidence/sensor_model.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/io/pose_noise_spec.hpp"
#include "evg/io/ranges_io.hpp"
#include "evg/map/map_builder.hpp"
#include "evg/map/registered_map.hpp"
#include "evg/stereo/stereo.hpp"
#include "output_guard.hpp"
#include "registration_report.hpp"
#include "rubber_sheet_option.hpp"
#include "terminal.hpp"

namespace evg::app {
namespace {

struct MapArgs {
  std::string dataset_dir, out, model_path, views, save_model, ranges, calibration, poses_out;
  bool register_stops = false;
  int refine_sweeps = 0;  ///< with --register: leave-one-out sweeps after the stop-by-stop pass
  std::string residual;
  std::string samples_from = "evidence";
  std::string odometry_noise;             ///< with --register: the stated odometry noise spec
  io::PoseNoise odometry_stated;          ///< odometry_noise parsed (run_map, before any work)
  double registration_sigma = 0;          ///< with registration_sigma_given: --registration-sigma
  bool registration_sigma_given = false;  ///< else chosen_registration_sigma(residual)
  std::string rotation_trust = "radius";  ///< with --odometry-noise
  float normalise = mapper::RegisterParams{}.normalised_log_odds;
  std::string prior_probe = "off";
  std::string consistency = "on";
  bool no_colour_correction = false;
  RubberSheetArgs sheet;
};

bool on_off(const std::string& value, const std::string& key) {
  if (value == "on") return true;
  if (value == "off") return false;
  throw InputError("", 0, key, "must be 'on' or 'off', got '" + value + "'");
}

void print_summary(const DenseGrid<float>& grid, const mapper::MapStats& stats) {
  const Thresholds th;
  std::size_t occupied = 0, empty = 0;
  for (float v : grid.values()) {
    const CellClass c = th.classify(v);
    occupied += c == CellClass::kOccupied;
    empty += c == CellClass::kEmpty;
  }
  std::printf("views %zu, rays added %zu, skipped %zu, cell updates %zu\n", stats.views,
              stats.rays_added, stats.rays_skipped, stats.cell_updates);
  if (stats.rays_dropped + stats.rays_unconfirmed + stats.rays_truncated > 0)
    std::printf("consistency pass: %zu rays dropped, %zu unconfirmed, %zu truncated\n",
                stats.rays_dropped, stats.rays_unconfirmed, stats.rays_truncated);
  if (stats.cells_contested > 0)
    std::printf("contested cells kept from free: %zu\n", stats.cells_contested);
  std::printf("stereo %.2f s, evidence %.2f s (%.0f rays/s)\n", stats.ranging_seconds,
              stats.evidence_seconds,
              stats.evidence_seconds > 0
                  ? (stats.rays_added + stats.rays_skipped) / stats.evidence_seconds
                  : 0.0);
  std::printf("cells: %zu occupied (> %.1f), %zu empty (< %.1f), %zu unknown of %zu\n", occupied,
              th.occupied, empty, th.empty, grid.size() - occupied - empty, grid.size());
}

mapper::MapStats map_from_ranges(const MapArgs& a, const io::Dataset& dataset,
                                 const std::vector<std::size_t>& views,
                                 const mapper::SensorModel& model,
                                 const mapper::MapOptions& options) {
  std::vector<std::string> ids;
  for (std::size_t v : views) ids.push_back(dataset.views[v].id);
  io::RangesFile file = io::read_ranges(a.ranges);
  const std::vector<evg::ViewRanges> ranged = io::take_views(file, ids, a.ranges, "--ranges");
  mapper::MapStats stats;
  const DenseGrid<float> grid = mapper::build_map_from_ranges(
      dataset.grid, dataset.rig, ranged, model, options, progress_printer(), &stats);
  io::write_grid(a.out, grid);
  print_summary(grid, stats);
  return stats;
}

nlohmann::json pose_entry(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  const Vec3 t = T.translation();
  return {{"translation", {t.x(), t.y(), t.z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

void write_poses(const std::string& path, const io::Dataset& dataset,
                 const std::vector<std::size_t>& views, const mapper::RegisteredMap& m) {
  nlohmann::json j;
  j["format"] = "evgrid-registered-poses";
  j["version"] = 1;
  j["dataset"] = dataset.name;
  j["frame"] = "the first stop's reported world frame";
  j["stops"] = nlohmann::json::array();
  std::map<int, Pose> correction;
  for (const mapper::StopRegistration& s : m.stops) {
    correction[s.stop] = s.correction;
    j["stops"].push_back({{"stop", s.stop},
                          {"views", s.view_ids},
                          {"correction", pose_json(s.correction)},
                          {"first_guess", pose_json(s.first_guess)},
                          {"sequential_correction", pose_json(s.sequential_correction)},
                          {"registered", s.registered},
                          {"converged", s.converged},
                          {"weak_directions", s.weak},
                          {"iterations", s.iterations},
                          {"samples", s.samples},
                          {"seconds", s.seconds}});
  }
  j["views"] = nlohmann::json::array();
  for (std::size_t v : views) {
    const io::ViewRecord& view = dataset.views[v];
    j["views"].push_back(
        {{"id", view.id},
         {"stop", view.stop},
         {"T_world_rig_reported", pose_entry(view.T_world_rig)},
         {"T_world_rig", pose_entry(correction.at(view.stop) * view.T_world_rig)}});
  }
  write_json_file(path, j);
}

void map_registered(const MapArgs& a, const io::Dataset& dataset,
                    const std::vector<std::size_t>& views, const mapper::SensorModel& model,
                    const mapper::MapOptions& options) {
  mapper::RegisterParams params;
  params.normalised_log_odds = a.normalise;
  params.residual = parse_residual(a.residual, parse_samples_from(a.samples_from));
  params.registration_sigma_m = a.registration_sigma_given
                                    ? a.registration_sigma
                                    : mapper::chosen_registration_sigma(params.residual);
  params.trust_rotations_at_radius = a.rotation_trust == "radius";
  params.validate("--normalise");
  mapper::OdometryPrior odometry;
  if (!a.odometry_noise.empty()) {
    std::map<int, std::size_t> views_of_stop;
    for (std::size_t v : views) {
      ++views_of_stop[dataset.views[v].stop];
      odometry.rig_position.push_back(dataset.views[v].T_world_rig.translation());
    }
    std::size_t fewest = views.size();
    for (const auto& [stop, n] : views_of_stop) fewest = std::min(fewest, n);
    odometry.sigma = mapper::relative_stop_sigma(a.odometry_stated, fewest);
    std::fprintf(stderr,
                 "odometry prior per stop: %.1f %.1f %.1f mm, %.2f %.2f %.2f deg; a registration "
                 "trusted to %.1f mm\n",
                 1e3 * odometry.sigma[0], 1e3 * odometry.sigma[1], 1e3 * odometry.sigma[2],
                 odometry.sigma[3] / kPi * 180, odometry.sigma[4] / kPi * 180,
                 odometry.sigma[5] / kPi * 180, 1e3 * params.registration_sigma_m);
  }
  std::vector<evg::ViewRanges> ranged;
  std::vector<int> stop_of_view;
  const ProgressFn progress = progress_printer();
  if (!a.ranges.empty()) {
    std::vector<std::string> ids;
    for (std::size_t v : views) ids.push_back(dataset.views[v].id);
    io::RangesFile file = io::read_ranges(a.ranges);
    ranged = io::take_views(file, ids, a.ranges, "--ranges");
  } else {
    const mapper::ViewRanger ranger = mapper::stereo_view_ranger(dataset.rig, {});
    for (std::size_t i = 0; i < views.size(); ++i) {
      ranged.push_back(ranger(dataset, views[i]));
      progress("stereo", i + 1, views.size());
    }
  }
  for (std::size_t v : views) stop_of_view.push_back(dataset.views[v].stop);
  const mapper::RegisteredMap m = mapper::build_registered_map(
      dataset.grid, dataset.rig, ranged, stop_of_view, model, options, params, progress, odometry,
      parse_samples_from(a.samples_from) ? mapper::SamplesFrom::kHits
                                         : mapper::SamplesFrom::kEvidence,
      a.refine_sweeps);
  io::write_grid(a.out, m.grid);
  write_poses(a.poses_out, dataset, views, m);
  print_summary(m.grid, m.stats);
  int unconverged = 0, weak = 0;
  for (const mapper::StopRegistration& s : m.stops) {
    unconverged += s.registered && !s.converged;
    weak += !s.weak.empty();
  }
  std::printf("registered %zu stops (%d not converged, %d with a weak direction)\n",
              m.stops.size() - 1, unconverged, weak);
  std::printf("wrote %s\nwrote %s\n", a.out.c_str(), a.poses_out.c_str());
}

void run_map_checked(const MapArgs& a);

void run_map(const MapArgs& a) {
  if (a.sheet.enabled() && !a.ranges.empty())
    throw InputError("", 0, "--rubber-sheet", "runs stereo, so it cannot go with --ranges");
  if (a.sheet.enabled() && a.register_stops)
    throw InputError("", 0, "--rubber-sheet", "does not go with --register yet");
  if (!a.poses_out.empty() && !a.register_stops)
    throw InputError("", 0, "--poses-out", "needs --register");
  if (!a.odometry_noise.empty() && !a.register_stops)
    throw InputError("", 0, "--odometry-noise", "needs --register");
  parse_samples_from(a.samples_from);  // a bad value fails before anything is read
  if (a.samples_from != "evidence" && !a.register_stops)
    throw InputError("", 0, "--samples-from", "needs --register");
  if (a.refine_sweeps != 0 && !a.register_stops)
    throw InputError("", 0, "--refine-sweeps", "needs --register");
  if (a.refine_sweeps < 0 || a.refine_sweeps > mapper::kMaxRefineSweeps)
    throw InputError("", 0, "--refine-sweeps",
                     "must be 0 to " + std::to_string(mapper::kMaxRefineSweeps) + ", got " +
                         std::to_string(a.refine_sweeps));
  if (a.refine_sweeps != 0 && a.samples_from != "hits")
    throw InputError("", 0, "--refine-sweeps", "needs --samples-from hits");
  if (a.rotation_trust != "radius" && a.rotation_trust != "information")
    throw InputError("", 0, "--rotation-trust",
                     "must be radius or information, got '" + a.rotation_trust + "'");
  if (a.rotation_trust != "radius" && a.odometry_noise.empty())
    throw InputError("", 0, "--rotation-trust", "needs --odometry-noise");
  if (a.registration_sigma_given && !(a.registration_sigma > 0 && a.registration_sigma < 10))
    throw InputError("", 0, "--registration-sigma",
                     "must be in (0, 10) m, got " + std::to_string(a.registration_sigma));
  MapArgs args = a;
  if (!args.odometry_noise.empty())
    args.odometry_stated = io::parse_pose_noise(args.odometry_noise, "--odometry-noise");
  if (args.register_stops && args.poses_out.empty()) {
    const std::string::size_type dot = args.out.rfind('.');
    args.poses_out = (dot == std::string::npos || args.out.find('/', dot) != std::string::npos
                          ? args.out
                          : args.out.substr(0, dot)) +
                     ".poses.json";
  }
  run_map_checked(args);
}

void run_map_checked(const MapArgs& a) {
  refuse_outputs_over_inputs({{"--out", a.out},
                              {"--save-model", a.save_model},
                              {"--poses-out", a.poses_out},
                              {"--rubber-sheet-out", a.sheet.out}},
                             {{"dataset", a.dataset_dir},
                              {"--calibration", a.calibration},
                              {"--model", a.model_path},
                              {"--ranges", a.ranges}});
  const io::Dataset dataset =
      read_dataset_calibrated(a.dataset_dir, a.calibration, !a.no_colour_correction);
  const mapper::SensorModel model =
      a.model_path.empty() ? mapper::SensorModel() : mapper::load_sensor_model(a.model_path);
  mapper::MapOptions options;
  options.prior_probe = on_off(a.prior_probe, "--prior-probe");
  options.consistency_pass = on_off(a.consistency, "--consistency");
  const std::vector<std::size_t> views = a.views.empty()
                                             ? mapper::ground_views(dataset)
                                             : mapper::parse_ground_view_list(dataset, a.views);
  if (views.empty())
    throw InputError(a.dataset_dir, 0, "views", "the data set has no ground views");
  std::fprintf(stderr, "mapping %zu views of %s into %dx%dx%d cells, Prior Probe %s\n",
               views.size(), a.dataset_dir.c_str(), dataset.grid.dims.x(), dataset.grid.dims.y(),
               dataset.grid.dims.z(), options.prior_probe ? "on" : "off");
  if (a.register_stops) {
    map_registered(a, dataset, views, model, options);
    if (!a.save_model.empty()) mapper::save_sensor_model(a.save_model, model);
    return;
  }
  if (!a.ranges.empty()) {
    map_from_ranges(a, dataset, views, model, options);
    if (!a.save_model.empty()) mapper::save_sensor_model(a.save_model, model);
    std::printf("wrote %s\n", a.out.c_str());
    return;
  }
  mapper::MapStats stats;
  mapper::StereoParams stereo;
  a.sheet.adjust(stereo);
  std::shared_ptr<mapper::RubberSheet> sheet;
  RubberSheetHistory history;
  mapper::ViewRanger ranger;
  if (a.sheet.enabled()) {
    sheet = std::make_shared<mapper::RubberSheet>(
        mapper::StereoRanger(dataset.rig, stereo).make_rubber_sheet(a.sheet.sheet_params()));
    // build_map ranges the views in order, so each sees the field of the views before it.
    ranger = [inner = mapper::stereo_view_ranger(dataset.rig, stereo, sheet), sheet, &history](
                 const io::Dataset& d, std::size_t v) {
      ViewRanges r = inner(d, v);
      history.record(*sheet, r.view_id);
      return r;
    };
  } else {
    ranger = mapper::stereo_view_ranger(dataset.rig, stereo);
  }
  const DenseGrid<float> grid =
      mapper::build_map(dataset, views, ranger, model, options, progress_printer(), &stats);
  io::write_grid(a.out, grid);
  if (!a.save_model.empty()) mapper::save_sensor_model(a.save_model, model);
  if (sheet && !a.sheet.out.empty())
    write_rubber_sheet(a.sheet.out, a.dataset_dir, *sheet, history, dataset.rig);
  print_summary(grid, stats);
  if (sheet) print_rubber_sheet(*sheet, dataset.rig);
  std::printf("wrote %s\n", a.out.c_str());
  if (sheet && !a.sheet.out.empty()) std::printf("wrote %s\n", a.sheet.out.c_str());
}

const RegisterCommand kMap{
    {"map", "Build an evidence grid from a data set's ground views", [](CLI::App& sub) {
       auto a = std::make_shared<MapArgs>();
       sub.add_option("dataset", a->dataset_dir, "data set directory")->required();
       sub.add_option("--out", a->out, "grid file to write (.evg)")->required();
       add_calibration_option(sub, a->calibration, a->no_colour_correction);
       sub.add_option("--model", a->model_path, "sensor model JSON (default: the hand-set model)");
       sub.add_option("--views", a->views,
                      "views to map: indices, ranges a-b or ids "
                      "(default: all ground views)");
       sub.add_option("--prior-probe", a->prior_probe, "on|off: the prior from the grid's evidence")
           ->default_val("off");
       sub.add_option("--consistency", a->consistency,
                      "on|off: add every ray a second time, checked against the first pass's "
                      "grid (drops rays whose peak lies in seen free space, stops empty "
                      "evidence at agreed surfaces)")
           ->default_val("on");
       sub.add_option("--ranges", a->ranges,
                      "map the ranges an `evgrid stereo` run wrote (.evr) instead of running "
                      "stereo; it must hold every view mapped");
       sub.add_option("--save-model", a->save_model, "also write the sensor model used (JSON)");
       sub.add_flag("--register", a->register_stops,
                    "register each stop's evidence against the map of the stops before it "
                    "(for data sets made with --pose-noise; docs/registration.md)");
       sub.add_option("--poses-out", a->poses_out,
                      "with --register: the corrected poses (JSON; default: OUT with "
                      ".poses.json)");
       sub.add_option("--odometry-noise", a->odometry_noise,
                      "with --register: the odometry's stated noise, in --pose-noise's syntax "
                      "(e.g. drift=2cm,1deg); each registration is pulled toward the reported "
                      "motion by it (default: no such pull)");
       CLI::Option* sigma = sub.add_option(
           "--registration-sigma", a->registration_sigma,
           "with --odometry-noise: how far one registration is trusted along the direction it "
           "fixes best [m] (default: 0.008, with --residual plane 0.004)");
       sub.add_option("--rotation-trust", a->rotation_trust,
                      "with --odometry-noise: radius (the best-fixed rotation trusted to "
                      "--registration-sigma at the samples' RMS radius) or information "
                      "(rotations trusted in proportion to their information)")
           ->capture_default_str();
       sub.add_option("--refine-sweeps", a->refine_sweeps,
                      "with --register --samples-from hits: after the stop-by-stop pass, register "
                      "each stop again against all the other stops' hits, this many times over "
                      "(docs/registration.md, \"Leave-one-out sweeps\")")
           ->default_val(0);
       add_normalise_option(sub, a->normalise);
       add_residual_option(sub, a->residual);
       add_samples_from_option(sub, a->samples_from);
       add_rubber_sheet_options(sub, a->sheet);
       sub.callback([a, sigma] {
         a->registration_sigma_given = sigma->count() > 0;
         run_map(*a);
       });
     }}};

}  // namespace
}  // namespace evg::app
