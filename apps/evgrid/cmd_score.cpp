// evgrid score: judge a map against the truth of its data set (docs/metrics.md).
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/io/ranges_io.hpp"
#include "evg/metrics/baseline.hpp"
#include "evg/metrics/range_score.hpp"
#include "evg/metrics/score_inputs.hpp"
#include "evg/metrics/score_json.hpp"
#include "evg/metrics/score_pictures.hpp"
#include "evg/metrics/score_report.hpp"
#include "output_guard.hpp"
#include "terminal.hpp"

namespace evg::app {
namespace {

struct ScoreOptions {
  std::string grid;     ///< evidence grid (.evg)
  std::string dataset;  ///< data set directory holding truth/
  std::string json_out, baseline, pictures;
  std::vector<std::string> bands, tolerances;
  std::vector<double> slices;  ///< [m above floor]
  Thresholds thresholds;
  int picture_scale = 1;
  double robot_height = 0.0, robot_radius = 0.0;                ///< [m], where given
  double robot_clearance = metrics::RobotParams{}.clearance_m;  ///< [m]
  bool robot_height_given = false, robot_radius_given = false;
  std::string ranges;  ///< stereo ranges file (.evr): the --ranges mode
};

double parse_number(const std::string& text, const std::string& key) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError("--bands", 0, key, "'" + text + "' is not a number");
}

/// "name:min:max" per band, heights in metres above the floor.
std::vector<metrics::HeightBand> parse_bands(const std::vector<std::string>& specs) {
  std::vector<metrics::HeightBand> bands;
  for (const std::string& s : specs) {
    const auto a = s.find(':'), b = s.find(':', a == std::string::npos ? a : a + 1);
    if (a == std::string::npos || b == std::string::npos || s.find(':', b + 1) != std::string::npos)
      throw InputError("--bands", 0, s, "expected NAME:MIN_M:MAX_M, e.g. knee:0.15:0.8");
    const std::string name = s.substr(0, a);
    bands.push_back({name, parse_number(s.substr(a + 1, b - a - 1), name),
                     parse_number(s.substr(b + 1), name)});
  }
  return bands;
}

void compare_with_baseline(const metrics::GridScore& score, const ScoreOptions& o) {
  metrics::Tolerances tolerances;
  for (const std::string& t : o.tolerances) tolerances.set_from_text(t);
  const auto comparison = metrics::compare_to_baseline(score, o.baseline, tolerances);
  std::printf("%s", metrics::format_baseline_report(comparison, o.baseline).c_str());
  if (comparison.regressed()) {
    std::fprintf(stderr, "evgrid score: REGRESSION: %zu metrics worse than %s\n",
                 comparison.with(metrics::Change::kWorse).size(), o.baseline.c_str());
    throw ExitStatus{3};
  }
}

/// The robot as the options give it (defaults where not given).
metrics::RobotParams given_robot(const ScoreOptions& o) {
  metrics::RobotParams robot;
  if (o.robot_height_given) robot.height_m = o.robot_height;
  if (o.robot_radius_given) robot.radius_m = o.robot_radius;
  robot.clearance_m = o.robot_clearance;
  return robot;
}

/// The robot of the traversable block: the options where given, else a robot the rig's height
/// plus 0.3 m tall. Without a height from either (a data set with no ground view), or when
/// the default robot does not fit the grid, the block is left out with a note.
std::optional<metrics::RobotParams> robot_for(const ScoreOptions& o,
                                              const metrics::ScoreInputs& inputs) {
  metrics::RobotParams robot = given_robot(o);
  if (o.robot_height_given) return robot;
  if (!inputs.rig_height_m) {
    std::printf(
        "\ntraversable: not scored: the data set has no ground view to take the rig "
        "height from; give --robot-height\n");
    return std::nullopt;
  }
  robot.height_m = *inputs.rig_height_m + metrics::kRobotHeightAboveRigM;
  try {
    robot.validate(inputs.classes.spec(), inputs.floor_z);
  } catch (const InputError& e) {
    if (e.file() != "--robot-height") throw;  // a bad --robot-radius is the user's to mend
    std::printf("\ntraversable: not scored with the default robot (rig height + %.2f m): %s\n",
                metrics::kRobotHeightAboveRigM, e.what());
    return std::nullopt;
  }
  return robot;
}

/// The grid mode: GRID against DATASET's truth.
void score_grid(const ScoreOptions& o) {
  metrics::ScoreParams params;
  params.thresholds = o.thresholds;
  if (!o.bands.empty()) params.bands = parse_bands(o.bands);
  params.validate();
  metrics::PictureParams pictures;
  pictures.slice_heights_m = o.slices;
  pictures.pixels_per_cell = o.picture_scale;
  pictures.validate();
  given_robot(o).validate_values();  // the options' values, before anything is read
  const ProgressFn progress = progress_printer();
  const metrics::ScoreInputs inputs =
      metrics::load_score_inputs(o.grid, o.dataset, params.thresholds, progress);
  params.robot = robot_for(o, inputs);
  const metrics::GridScore score = metrics::score(inputs, params, progress);
  std::printf("%s", metrics::format_score_table(score).c_str());
  if (!o.json_out.empty()) {
    metrics::write_score_json(o.json_out, score);
    std::printf("\nwrote %s\n", o.json_out.c_str());
  }
  if (!o.pictures.empty()) {
    const auto written =
        metrics::write_score_pictures(o.pictures, inputs.classes, inputs.truth, inputs.floor_z,
                                      pictures, score.traversable ? &*score.traversable : nullptr);
    std::printf("wrote %zu files into %s (each picture carries its colour key; key.txt too)\n",
                written.size(), o.pictures.c_str());
  }
  if (!o.baseline.empty()) compare_with_baseline(score, o);
}

/// The ranges mode: an `evgrid stereo` ranges file against DATASET's truth.
void score_ranges(const ScoreOptions& o) {
  if (!o.grid.empty()) throw InputError("score", 0, "GRID", "give a grid or --ranges, not both");
  const metrics::RangeScore score =
      metrics::score_ranges(io::read_ranges(o.ranges), o.dataset, {}, progress_printer());
  std::printf("%s", metrics::format_range_score(score).c_str());
  if (!o.json_out.empty()) {
    metrics::write_range_score_json(o.json_out, score);
    std::printf("\nwrote %s\n", o.json_out.c_str());
  }
}

void run(const ScoreOptions& o) {
  refuse_outputs_over_inputs({{"--json", o.json_out}, {"--pictures", o.pictures}},
                             {{"GRID", o.grid},
                              {"--truth", o.dataset},
                              {"--ranges", o.ranges},
                              {"--baseline", o.baseline}});
  if (!o.ranges.empty()) return score_ranges(o);
  if (o.grid.empty()) throw InputError("score", 0, "GRID", "give the evidence grid to score");
  score_grid(o);
}

void setup(CLI::App& sub) {
  auto o = std::make_shared<ScoreOptions>();
  sub.add_option("GRID", o->grid,
                 "evidence grid (.evg); a GRID.colour.evc beside it is scored too");
  sub.add_option("--truth", o->dataset, "data set directory with the truth")->required();
  sub.add_option("--ranges", o->ranges, "score this stereo ranges file (.evr) instead of a grid");
  sub.add_option("--json", o->json_out, "write the scores as JSON here");
  sub.add_option("--baseline", o->baseline, "compare with an earlier --json; exit 3 if worse");
  sub.add_option("--tolerance", o->tolerances,
                 "KEY=VALUE: ratio, distance [m], colour [grey levels] or a metric name")
      ->delimiter(',');
  sub.add_option("--occupied-threshold", o->thresholds.occupied, "log-odds above: occupied")
      ->capture_default_str();
  sub.add_option("--empty-threshold", o->thresholds.empty, "log-odds below: empty")
      ->capture_default_str();
  sub.add_option("--bands", o->bands,
                 "NAME:MIN_M:MAX_M,... heights above the floor "
                 "(default mouse:0:0.15,knee:0.15:0.8,eye:0.8:2.0)")
      ->delimiter(',');
  sub.add_option("--pictures", o->pictures, "write plan.png and slices into this directory");
  sub.add_option("--slices", o->slices, "slice heights above the floor [m], e.g. 0.1,0.5,1.2")
      ->delimiter(',');
  sub.add_option("--picture-scale", o->picture_scale, "pixels per cell in pictures")
      ->capture_default_str();
  auto* height = sub.add_option("--robot-height", o->robot_height,
                                "traversable floor: robot height above the floor [m] "
                                "(default: the rig height + 0.3)");
  sub.add_option("--robot-clearance", o->robot_clearance,
                 "traversable floor: robot bottom above the floor [m]")
      ->capture_default_str();
  auto* radius = sub.add_option("--robot-radius", o->robot_radius,
                                "traversable floor: robot footprint radius [m] (default 0.25)");
  sub.callback([o, height, radius] {
    o->robot_height_given = height->count() > 0;
    o->robot_radius_given = radius->count() > 0;
    run(*o);
  });
}

const RegisterCommand kRegister{
    {"score", "score an evidence grid against the truth (and a baseline)", setup}};

}  // namespace
}  // namespace evg::app
