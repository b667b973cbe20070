// The learning criterion: colour variance of the lean and fat grids (Two Thresholds).
#include "evg/learn/learn.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "evg/core/error.hpp"
#include "evg/map/stereo_hits.hpp"

namespace evg::mapper {
namespace {

/// Fraction of touched cells (evidence != 0) that the thresholds leave unknown.
double unknown_fraction(const DenseGrid<float>& grid, const Thresholds& t) {
  using Counts = std::pair<std::size_t, std::size_t>;  // touched, unknown
  const Counts c = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, grid.size(), 1 << 16), Counts{0, 0},
      [&](const tbb::blocked_range<std::size_t>& r, Counts acc) {
        for (std::size_t n = r.begin(); n != r.end(); ++n) {
          const float v = grid[n];
          if (v == 0.0f) continue;
          ++acc.first;
          if (t.classify(v) == CellClass::kUnknown) ++acc.second;
        }
        return acc;
      },
      [](Counts a, const Counts& b) {
        return Counts{a.first + b.first, a.second + b.second};
      });
  return c.first ? double(c.second) / double(c.first) : 1.0;
}

/// Of `hits` (those inside the grid), how many lie inside and how many in a cell called empty.
struct HitCounts {
  std::size_t inside = 0, empty = 0;
};
HitCounts hits_in_empty_cells(const DenseGrid<float>& grid, const std::vector<Vec3>& hits,
                              const Thresholds& t) {
  const GridSpec& spec = grid.spec();
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, hits.size(), 1 << 14), HitCounts{},
      [&](const tbb::blocked_range<std::size_t>& r, HitCounts acc) {
        for (std::size_t n = r.begin(); n != r.end(); ++n) {
          const CellIndex cell = spec.cell_of(hits[n]);
          if (!spec.contains(cell)) continue;
          ++acc.inside;
          if (t.classify(grid.at(cell)) == CellClass::kEmpty) ++acc.empty;
        }
        return acc;
      },
      [](HitCounts a, const HitCounts& b) {
        return HitCounts{a.inside + b.inside, a.empty + b.empty};
      });
}

double fraction(const HitCounts& c) { return c.inside ? double(c.empty) / double(c.inside) : 0.0; }

/// The learning views in two halves by alternate stops (in order of first appearance).
std::array<std::vector<ViewRanges>, 2> halves_by_stop(const LearnData& data) {
  if (!data.ranges_stops.empty() && data.ranges_stops.size() != data.ranges.size())
    throw ShapeError("learning: " + std::to_string(data.ranges_stops.size()) + " stops for " +
                     std::to_string(data.ranges.size()) + " ranged views");
  std::array<std::vector<ViewRanges>, 2> out;
  std::vector<int> stops;  // distinct, in order of first appearance
  for (std::size_t i = 0; i < data.ranges.size(); ++i) {
    const int stop = data.ranges_stops.empty() ? int(i) : data.ranges_stops[i];
    auto it = std::find(stops.begin(), stops.end(), stop);
    const std::size_t rank = std::size_t(it - stops.begin());
    if (it == stops.end()) stops.push_back(stop);
    out[rank % 2].push_back(data.ranges[i]);
  }
  return out;
}

/// Each half's best matches against the map of the other half's views.
double held_out_contradiction(const LearnData& data, const SensorModel& model,
                              const MapOptions& map_options, const Thresholds& t) {
  const auto halves = halves_by_stop(data);
  HitCounts total;
  for (int h = 0; h < 2; ++h) {
    if (halves[h].empty() || halves[1 - h].empty()) continue;
    const DenseGrid<float> other =
        build_map_from_ranges(data.spec, data.rig, halves[1 - h], model, map_options);
    const HitCounts c = hits_in_empty_cells(other, stereo_hits(halves[h], data.spec, model), t);
    total.inside += c.inside;
    total.empty += c.empty;
  }
  return fraction(total);
}

}  // namespace

std::vector<LearnedParameter> default_learned_parameters() {
  return {{"noise_sigma_grey", 0.1, 4.0},   {"prior_far_bias", 0.0, 3.0},
          {"range_sigma_px", 0.1, 3.0},     {"range_sigma_min_m", 0.005, 0.06},
          {"occupied_sharpness", 0.0, 2.0}, {"occupied_weight", 0.3, 4.0},
          {"empty_weight", 0.05, 2.0},      {"empty_margin_sigmas", 0.5, 4.0},
          {"cone_half_width_px", 0.3, 4.0}, {"occupied_lateral_scale", 0.5, 3.0},
          {"lateral_edge_cells", 0.1, 2.0}, {"prior_probe_scale", 0.05, 3.0}};
}

std::vector<LearnedParameter> learned_parameters_by_name(const std::vector<std::string>& names) {
  const std::vector<LearnedParameter> defaults = default_learned_parameters();
  std::vector<LearnedParameter> out;
  for (const std::string& name : names) {
    bool found = false;
    for (const LearnedParameter& p : defaults) {
      if (p.name != name) continue;
      out.push_back(p);
      found = true;
    }
    if (found) continue;
    for (const SensorParameter& p : sensor_parameters()) {  // any other tunable, full range
      if (p.name != name) continue;
      out.push_back({name, p.lower, p.upper});
      found = true;
    }
    if (!found) throw InputError("", 0, "--params", "'" + name + "' is not a sensor parameter");
  }
  return out;
}

void LearnOptions::validate() const {
  if (parameters.empty()) throw InputError("", 0, "parameters", "nothing to learn");
  for (const LearnedParameter& p : parameters)
    if (!(p.lower < p.upper)) throw InputError("", 0, p.name, "lower bound must be below upper");
  if (max_evals < 1) throw InputError("", 0, "max_evals", "must be at least 1");
  if (algorithm != "bobyqa" && algorithm != "sbplx" && algorithm != "neldermead")
    throw InputError("", 0, "algorithm", "'" + algorithm + "': use bobyqa, sbplx or neldermead");
  if (!(initial_step > 0 && initial_step <= 0.5))
    throw InputError("", 0, "initial_step", "must be in (0, 0.5]");
  thresholds.validate();
  if (!(unknown_penalty >= 0)) throw InputError("", 0, "unknown_penalty", "must be >= 0");
  if (!(miss_penalty >= 0)) throw InputError("", 0, "miss_penalty", "must be >= 0");
  if (pixel_stride < 1) throw InputError("", 0, "pixel_stride", "must be at least 1");
  if (!(prediction_weight >= 0 && prediction_weight <= 100))
    throw InputError("", 0, "prediction_weight", "must be in [0, 100]");
  if (!(contradiction_penalty >= 0))
    throw InputError("", 0, "contradiction_penalty", "must be >= 0");
  if (!(contradiction_reference >= 0 && contradiction_reference <= 1))
    throw InputError("", 0, "contradiction_reference", "must be in [0, 1]");
}

Criterion evaluate_criterion(const LearnData& data, const SensorModel& model,
                             const LearnOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MapOptions map_options;  // the map as `evgrid map` builds it: both passes, contested cells
  map_options.prior_probe = options.prior_probe;
  const DenseGrid<float> grid =
      build_map_from_ranges(data.spec, data.rig, data.ranges, model, map_options);
  const auto mapped = std::chrono::steady_clock::now();
  ColourOptions lean;
  lean.pixel_stride = options.pixel_stride;
  lean.opaque_above = options.thresholds.occupied;
  ColourOptions fat = lean;
  // Unknown cells are opaque in the fat grid; the overhead and training cameras, which no
  // mapping ray passes, would sit inside them.
  fat.opaque_above = std::nextafter(options.thresholds.empty, -1e30f);
  fat.include_overhead = false;
  fat.include_training = false;
  // Prediction holds the training images out of the lean grid's paint: they judge it.
  const bool predict = options.prediction_weight > 0;
  if (predict) lean.include_training = false;
  const CellColours lean_colours = project_colours(grid, data.sources, lean);
  const ColourScore upper = score_colours(lean_colours);
  const ColourScore lower = score_colours(project_colours(grid, data.sources, fat));
  Criterion c;
  if (predict) {
    std::vector<ColourSource> training;
    for (const ColourSource& s : data.sources)
      if (s.kind == io::ViewKind::kTraining) training.push_back(s);
    if (training.empty())
      throw InputError("", 0, "prediction_weight", "needs training-camera images to predict");
    const ImagePrediction p = predict_images(grid, lean_colours, training, lean);
    c.prediction_error = p.mean_error_grey2;
    c.predicted_fraction = p.predicted_fraction();
    // An unpredicted pixel (no cell, or one no other image painted) costs what predicting
    // its image's mean colour would: carving a surface away never pays.
    c.prediction_cost = p.mean_cost_grey2;
  }
  const auto coloured = std::chrono::steady_clock::now();
  c.upper_variance = upper.mean_variance;
  c.lower_variance = lower.mean_variance;
  c.unknown_fraction = unknown_fraction(grid, options.thresholds);
  c.miss_fraction = 1.0 - 0.5 * (upper.hit_fraction + lower.hit_fraction);
  c.contradicted_fraction =
      options.contradiction_held_out
          ? held_out_contradiction(data, model, map_options, options.thresholds)
          : fraction(hits_in_empty_cells(grid, stereo_hits(data.ranges, data.spec, model),
                                         options.thresholds));
  c.score = 0.5 * (c.upper_variance + c.lower_variance) +
            options.unknown_penalty * c.unknown_fraction + options.miss_penalty * c.miss_fraction +
            options.prediction_weight * c.prediction_cost +
            options.contradiction_penalty *
                std::max(0.0, c.contradicted_fraction - options.contradiction_reference);
  using Seconds = std::chrono::duration<double>;
  c.seconds = Seconds(std::chrono::steady_clock::now() - start).count();
  c.map_seconds = Seconds(mapped - start).count();
  c.colour_seconds = Seconds(coloured - mapped).count();
  return c;
}

}  // namespace evg::mapper
