#pragma once
// Views -> evidence grid. Views are added in the given order; within a view every ray is
// probed (Prior Probe) and converted before any is added, and the cells are added in ray
// order, so the grid does not depend on thread scheduling.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/match_curve.hpp"
#include "evg/core/progress.hpp"
#include "evg/core/rig.hpp"
#include "evg/evidence/sensor_model.hpp"
#include "evg/io/dataset.hpp"
#include "evg/stereo/rubber_sheet.hpp"
#include "evg/stereo/stereo_params.hpp"

namespace evg::mapper {

/// Ranges one view of a data set (the stereo front end).
using ViewRanger = std::function<ViewRanges(const io::Dataset&, std::size_t view_index)>;

struct MapOptions {
  bool prior_probe = false;       ///< probe the grid for each ray's prior (else the default)
  bool consistency_pass = true;   ///< add every ray again, checked against the first pass
  std::size_t batch_rays = 2048;  ///< rays rasterised per batch (bounds the buffer memory)
  void validate() const;
};

/// What adding evidence did.
struct MapStats {
  std::size_t views = 0;
  std::size_t rays_added = 0;        ///< rays that put a cone into the grid
  std::size_t rays_skipped = 0;      ///< no valid curve, too far, or too unsure
  std::size_t rays_dropped = 0;      ///< consistency pass: peak where the views saw free space
  std::size_t rays_truncated = 0;    ///< consistency pass: empty evidence stopped at a surface
  std::size_t rays_unconfirmed = 0;  ///< consistency pass: peak not confirmed, no empty evidence
  std::size_t cells_contested = 0;   ///< cells kept from free by their occupied support
  std::size_t cell_updates = 0;      ///< cell additions, summed over rays
  double ranging_seconds = 0;        ///< wall time in the stereo front end [s]
  double evidence_seconds = 0;       ///< wall time converting and adding evidence [s]
  MapStats& operator+=(const MapStats& o);
};

/// Adds one view's rays to `grid` (one pass, no contested-cell rule: the raw evidence). `rig`
/// gives each interest camera's focal length and baseline.
MapStats add_view_evidence(DenseGrid<float>& grid, const ViewRanges& view, const Rig& rig,
                           const SensorModel& model, const MapOptions& options);

/// Maps already-ranged views (learning caches the ranges) into a fresh grid.
[[nodiscard]] DenseGrid<float> build_map_from_ranges(const GridSpec& spec, const Rig& rig,
                                                     const std::vector<ViewRanges>& views,
                                                     const SensorModel& model,
                                                     const MapOptions& options,
                                                     const ProgressFn& progress = {},
                                                     MapStats* stats = nullptr);

/// The stereo front end as a ranger, its remap tables built once for `rig`. Throws
/// evg::InputError for bad parameters.
[[nodiscard]] ViewRanger stereo_view_ranger(const Rig& rig, const StereoParams& params);
/// The same with the rubber sheet: each view is ranged through `sheet`'s field and then teaches
/// it (views must come in run order, as build_map gives them). `sheet` must have been made for
/// the cameras `params` uses (StereoRanger::make_rubber_sheet).
[[nodiscard]] ViewRanger stereo_view_ranger(const Rig& rig, const StereoParams& params,
                                            std::shared_ptr<RubberSheet> sheet);

/// Ranges (with `ranger`) and maps the given views of a data set into a grid of its shape.
[[nodiscard]] DenseGrid<float> build_map(const io::Dataset& dataset,
                                         const std::vector<std::size_t>& views,
                                         const ViewRanger& ranger, const SensorModel& model,
                                         const MapOptions& options, const ProgressFn& progress = {},
                                         MapStats* stats = nullptr);

/// Indices of the data set's ground views, in order.
[[nodiscard]] std::vector<std::size_t> ground_views(const io::Dataset& dataset);

/// Parses a view list: comma-separated indices, index ranges "a-b" (inclusive) or view ids.
/// Throws evg::InputError naming `key` and the bad item.
[[nodiscard]] std::vector<std::size_t> parse_view_list(const io::Dataset& dataset,
                                                       const std::string& list,
                                                       const std::string& key = "--views");

/// parse_view_list() for commands that range views (stereo, map, learn): an overhead or
/// training view, which has no textured images, is refused naming it and its kind.
[[nodiscard]] std::vector<std::size_t> parse_ground_view_list(const io::Dataset& dataset,
                                                              const std::string& list,
                                                              const std::string& key = "--views");

}  // namespace evg::mapper
