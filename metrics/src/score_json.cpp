#include "evg/metrics/score_json.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "score_json_detail.hpp"

namespace evg::metrics {
namespace {

using nlohmann::json;

json value(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json to_json(const CellCounts& c) {
  return {{"occupied_called_occupied", c.occupied_called_occupied},
          {"occupied_called_unknown", c.occupied_called_unknown},
          {"occupied_called_empty", c.occupied_called_empty},
          {"free_called_occupied", c.free_called_occupied},
          {"free_called_unknown", c.free_called_unknown},
          {"free_called_empty", c.free_called_empty},
          {"predicted_near_true", c.predicted_near_true},
          {"true_near_predicted", c.true_near_predicted},
          {"observed", c.observed()},
          {"truly_occupied", c.truly_occupied()},
          {"truly_free", c.truly_free()},
          {"predicted_occupied", c.predicted_occupied()},
          {"predicted_empty", c.predicted_empty()},
          {"predicted_unknown", c.predicted_unknown()}};
}

json to_json(const DistanceStats& d) {
  return {{"count", d.count},
          {"mean", value(d.mean_m)},
          {"median", value(d.median_m)},
          {"p95", value(d.p95_m)},
          {"max", value(d.max_m)}};
}

json to_json(const BandScore& b) {
  const CellCounts& c = b.counts;
  json j = {{"range_m",
             b.band ? json::array({b.band->min_height_m, b.band->max_height_m}) : json(nullptr)},
            {"counts", to_json(c)},
            {"accuracy_m", to_json(b.accuracy)},
            {"completeness_m", to_json(b.completeness)}};
  for (const detail::RatioMetric& m : detail::ratio_metrics()) j[m.name] = value(m.of(c));
  return j;
}

json rgb(const std::optional<std::array<double, 3>>& v) {
  if (!v) return nullptr;
  return {{"r", (*v)[0]}, {"g", (*v)[1]}, {"b", (*v)[2]}};
}

json to_json(const ColourScore& s) {
  return {{"compared", s.compared},
          {"without_colour", s.without_colour},
          {"without_albedo", s.without_albedo},
          {"mean_abs", value(s.mean_abs)},
          {"rms", value(s.rms)},
          {"mean_abs_rgb", rgb(s.mean_abs_rgb)},
          {"rms_rgb", rgb(s.rms_rgb)}};
}

json to_json(const TraversableScore& t) {
  return {{"robot",
           {{"height_m", t.robot.height_m},
            {"radius_m", t.robot.radius_m},
            {"clearance_m", t.robot.clearance_m}}},
          {"layers", {t.first_layer, t.last_layer}},
          {"cell_area_m2", t.cell_area_m2},
          {"columns",
           {{"seen", t.seen},
            {"truly_traversable", t.truly_traversable},
            {"called_traversable", t.called_traversable},
            {"traversable_called", t.traversable_called},
            {"traversable_missed", t.traversable_missed},
            {"false_traversable", t.false_traversable}}},
          {"seen_m2", t.area_m2(t.seen)},
          {"truly_traversable_m2", t.area_m2(t.truly_traversable)},
          {"called_traversable_m2", t.area_m2(t.called_traversable)},
          {"traversable_called_m2", t.area_m2(t.traversable_called)},
          {"traversable_missed_m2", t.area_m2(t.traversable_missed)},
          {"false_traversable_m2", t.area_m2(t.false_traversable)},
          {"recall", value(t.recall())}};
}

}  // namespace

std::string score_to_json(const GridScore& s) {
  json bands = json::object();
  for (const BandScore& b : s.bands) bands[b.name] = to_json(b);
  const json j = {
      {"format", kScoreFormat},
      {"schema_version", kScoreSchemaVersion},
      {"grid", s.grid_path},
      {"dataset", s.dataset_dir},
      {"grid_spec",
       {{"dims", {s.spec.dims.x(), s.spec.dims.y(), s.spec.dims.z()}},
        {"cell_size", s.spec.cell_size},
        {"origin", {s.spec.origin.x(), s.spec.origin.y(), s.spec.origin.z()}}}},
      {"floor_z", s.floor_z},
      {"thresholds", {{"occupied", s.thresholds.occupied}, {"empty", s.thresholds.empty}}},
      {"cells", s.cells},
      {"truly_occupied_anywhere", s.truly_occupied},
      {"bands", bands},
      {"colour", s.colour ? to_json(*s.colour) : json(nullptr)},
      {"traversable", s.traversable ? to_json(*s.traversable) : json(nullptr)}};
  return j.dump(2) + "\n";
}

void write_score_json(const std::string& path, const GridScore& s) {
  const std::string text = score_to_json(s);
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << text;
    if (!out.flush()) throw IoError(path, "write failed");
  });
}

}  // namespace evg::metrics
