#include "evg/map/map_builder.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/evidence/consistency.hpp"
#include "evg/evidence/evidence.hpp"
#include "evg/evidence/evidence_batch.hpp"
#include "evg/evidence/prior_probe.hpp"
#include "evg/evidence/probability.hpp"
#include "evg/stereo/stereo.hpp"

namespace evg::mapper {
namespace {

constexpr std::size_t kRaysPerTask = 32;

// Phase one of a view: every ray's prior and posterior against the grid as it was before the
// view, so no ray of the view sees another's evidence.
std::vector<EvidenceRay> convert_rays(const DenseGrid<float>& grid, const ViewRanges& view,
                                      const std::vector<RayGeometry>& geometry,
                                      const SensorModel& model, bool prior_probe) {
  std::vector<EvidenceRay> rays(view.features.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), kRaysPerTask),
                    [&](const auto& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        const RangedFeature& f = view.features[i];
                        if (f.best < 0 || f.ranges.empty() || f.camera < 0 ||
                            std::size_t(f.camera) >= geometry.size())
                          continue;
                        const std::vector<double> prior =
                            prior_probe ? probe_prior(grid, f, model) : std::vector<double>();
                        rays[i] = make_evidence_ray(f, evidence_probabilities(f, model, prior),
                                                    geometry[f.camera], model);
                      }
                    });
  return rays;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool is_view_id(const io::Dataset& dataset, const std::string& s) {
  return std::any_of(dataset.views.begin(), dataset.views.end(),
                     [&](const io::ViewRecord& v) { return v.id == s; });
}

}  // namespace

void MapOptions::validate() const {
  if (batch_rays == 0) throw InputError("map options", 0, "batch_rays", "must be positive");
}

MapStats& MapStats::operator+=(const MapStats& o) {
  views += o.views;
  rays_added += o.rays_added;
  rays_skipped += o.rays_skipped;
  rays_dropped += o.rays_dropped;
  rays_truncated += o.rays_truncated;
  rays_unconfirmed += o.rays_unconfirmed;
  cells_contested += o.cells_contested;
  cell_updates += o.cell_updates;
  ranging_seconds += o.ranging_seconds;
  evidence_seconds += o.evidence_seconds;
  return *this;
}

namespace {

MapStats add_rays(DenseGrid<float>& grid, DenseGrid<std::uint8_t>* support,
                  const std::vector<EvidenceRay>& rays, const SensorModel& model,
                  const MapOptions& options) {
  MapStats stats;
  for (const EvidenceRay& r : rays) (r.empty() ? stats.rays_skipped : stats.rays_added)++;
  ConeBatchScratch scratch;  // in ray order per cell: deterministic sums and clamps
  for (std::size_t first = 0; first < rays.size(); first += options.batch_rays) {
    const std::size_t n = std::min(rays.size() - first, options.batch_rays);
    stats.cell_updates += add_cones(grid, rays.data() + first, n, model, scratch, support);
  }
  return stats;
}

// The first pass's rays of one view, checked against its grid; counts into `stats` what the
// check did.
std::vector<EvidenceRay> consistent_rays(const DenseGrid<float>& first_pass,
                                         std::vector<EvidenceRay> rays, const SensorModel& model,
                                         MapStats& stats) {
  std::vector<RayConsistency> verdict(rays.size(), RayConsistency::kKept);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), kRaysPerTask),
                    [&](const auto& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i)
                        if (!rays[i].empty())
                          verdict[i] = check_consistency(first_pass, model, rays[i]);
                    });
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (verdict[i] == RayConsistency::kDropped) ++stats.rays_dropped;
    if (verdict[i] == RayConsistency::kTruncated) ++stats.rays_truncated;
    if (verdict[i] == RayConsistency::kUnconfirmed) ++stats.rays_unconfirmed;
  }
  return rays;
}

// Adds every view's rays, `rays_of(v)` converting view v against the grid so far; with the
// consistency pass, keeps them and adds them again, checked, into a fresh grid. The final
// pass counts occupied support for the contested-cell rule.
template <class RaysOf>
DenseGrid<float> build_grid(const GridSpec& spec, std::size_t views, const SensorModel& model,
                            const MapOptions& options, const ProgressFn& progress, MapStats& total,
                            RaysOf&& rays_of) {
  const bool two_pass = options.consistency_pass;
  std::optional<DenseGrid<std::uint8_t>> support;
  if (model.contested_support_log_odds > 0) support.emplace(spec, std::uint8_t(0));
  DenseGrid<std::uint8_t>* first_support = two_pass || !support ? nullptr : &*support;
  DenseGrid<float> grid(spec, 0.0f);
  std::vector<std::vector<EvidenceRay>> kept(two_pass ? views : 0);
  for (std::size_t v = 0; v < views; ++v) {
    const auto start = std::chrono::steady_clock::now();
    const double ranging_before = total.ranging_seconds;
    std::vector<EvidenceRay> rays = rays_of(grid, v);
    MapStats view_stats = add_rays(grid, first_support, rays, model, options);
    view_stats.views = 1;  // rays_of's stereo, if any, is ranging time
    view_stats.evidence_seconds = seconds_since(start) - (total.ranging_seconds - ranging_before);
    total += view_stats;
    if (two_pass) kept[v] = std::move(rays);
    if (progress) progress(two_pass ? "first pass" : "map views", v + 1, views);
  }
  if (two_pass) {
    DenseGrid<float> second(spec, 0.0f);
    for (std::size_t v = 0; v < views; ++v) {
      const auto start = std::chrono::steady_clock::now();
      const std::vector<EvidenceRay> rays = consistent_rays(grid, std::move(kept[v]), model, total);
      const MapStats view_stats =
          add_rays(second, support ? &*support : nullptr, rays, model, options);
      total.evidence_seconds += seconds_since(start);
      total.cell_updates += view_stats.cell_updates;
      if (progress) progress("consistency pass", v + 1, views);
    }
    grid = std::move(second);
  }
  if (support)
    total.cells_contested = keep_contested_cells(grid, *support, model.contested_support_log_odds);
  return grid;
}

}  // namespace

MapStats add_view_evidence(DenseGrid<float>& grid, const ViewRanges& view, const Rig& rig,
                           const SensorModel& model, const MapOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MapStats stats = add_rays(grid, nullptr,
                            convert_rays(grid, view, ray_geometry(rig), model, options.prior_probe),
                            model, options);
  stats.views = 1;
  stats.evidence_seconds = seconds_since(start);
  return stats;
}

DenseGrid<float> build_map_from_ranges(const GridSpec& spec, const Rig& rig,
                                       const std::vector<ViewRanges>& views,
                                       const SensorModel& model, const MapOptions& options,
                                       const ProgressFn& progress, MapStats* stats) {
  spec.validate();
  model.validate();
  options.validate();
  const std::vector<RayGeometry> geometry = ray_geometry(rig);
  MapStats total;
  DenseGrid<float> grid =
      build_grid(spec, views.size(), model, options, progress, total,
                 [&](const DenseGrid<float>& g, std::size_t v) {
                   return convert_rays(g, views[v], geometry, model, options.prior_probe);
                 });
  if (stats) *stats = total;
  return grid;
}

ViewRanger stereo_view_ranger(const Rig& rig, const StereoParams& params) {
  params.validate();
  auto stereo = std::make_shared<StereoRanger>(rig, params);
  return [stereo](const io::Dataset& d, std::size_t v) { return stereo->range_view(d, v); };
}

ViewRanger stereo_view_ranger(const Rig& rig, const StereoParams& params,
                              std::shared_ptr<RubberSheet> sheet) {
  params.validate();
  auto stereo = std::make_shared<StereoRanger>(rig, params);
  if (!sheet || sheet->cameras() != stereo->cameras())
    throw InputError("map options", 0, "rubber_sheet", "no rubber sheet for the used cameras");
  return [stereo, sheet](const io::Dataset& d, std::size_t v) {
    return stereo->range_view(d, v, *sheet);
  };
}

DenseGrid<float> build_map(const io::Dataset& dataset, const std::vector<std::size_t>& views,
                           const ViewRanger& ranger, const SensorModel& model,
                           const MapOptions& options, const ProgressFn& progress, MapStats* stats) {
  dataset.grid.validate();
  model.validate();
  options.validate();
  for (std::size_t v : views)
    if (v >= dataset.views.size())
      throw InputError(dataset.path("dataset.json"), 0, "views",
                       "view " + std::to_string(v) + " does not exist");
  if (!ranger) throw InputError("map options", 0, "ranger", "no stereo front end given");
  const std::vector<RayGeometry> geometry = ray_geometry(dataset.rig);
  MapStats total;
  DenseGrid<float> grid =
      build_grid(dataset.grid, views.size(), model, options, progress, total,
                 [&](const DenseGrid<float>& g, std::size_t n) {
                   const auto start = std::chrono::steady_clock::now();
                   const ViewRanges ranges = ranger(dataset, views[n]);
                   total.ranging_seconds += seconds_since(start);
                   return convert_rays(g, ranges, geometry, model, options.prior_probe);
                 });
  if (stats) *stats = total;
  return grid;
}

std::vector<std::size_t> ground_views(const io::Dataset& dataset) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < dataset.views.size(); ++i)
    if (dataset.views[i].kind == io::ViewKind::kGround) out.push_back(i);
  return out;
}

std::vector<std::size_t> parse_view_list(const io::Dataset& dataset, const std::string& list,
                                         const std::string& key) {
  std::vector<std::size_t> out;
  std::stringstream in(list);
  std::string item;
  const std::size_t n = dataset.views.size();
  auto index_of = [&](const std::string& s) -> std::size_t {
    for (std::size_t i = 0; i < n; ++i)
      if (dataset.views[i].id == s) return i;
    std::size_t used = 0;
    unsigned long v = 0;
    try {
      v = std::stoul(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || s.empty() || v >= n)
      throw InputError("", 0, key,
                       "'" + s + "' is neither a view id nor an index below " + std::to_string(n));
    return std::size_t(v);
  };
  while (std::getline(in, item, ',')) {
    const auto dash = item.find('-', 1);
    if (dash == std::string::npos || is_view_id(dataset, item)) {
      out.push_back(index_of(item));
      continue;
    }
    const std::size_t a = index_of(item.substr(0, dash)), b = index_of(item.substr(dash + 1));
    if (b < a) throw InputError("", 0, key, "range '" + item + "' runs backwards");
    for (std::size_t i = a; i <= b; ++i) out.push_back(i);
  }
  if (out.empty()) throw InputError("", 0, key, "lists no views");
  return out;
}

std::vector<std::size_t> parse_ground_view_list(const io::Dataset& dataset, const std::string& list,
                                                const std::string& key) {
  std::vector<std::size_t> views = parse_view_list(dataset, list, key);
  for (std::size_t v : views)
    if (dataset.views[v].kind != io::ViewKind::kGround)
      throw InputError("", 0, key,
                       "view " + dataset.views[v].id + " is " +
                           (dataset.views[v].kind == io::ViewKind::kOverhead ? "an " : "a ") +
                           to_string(dataset.views[v].kind) +
                           " view; only ground views are ranged");
  return views;
}

}  // namespace evg::mapper
