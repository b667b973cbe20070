// Stop-by-stop registration into a growing map, then one map of the corrected views.
#include "evg/map/registered_map.hpp"

#include <chrono>

#include "evg/core/error.hpp"

namespace evg::mapper {

ViewRanges transformed(const ViewRanges& view, const Pose& T) {
  ViewRanges out = view;
  for (RangedFeature& f : out.features) {
    f.origin_world = T * f.origin_world;
    f.direction_world = (T.linear() * f.direction_world).normalized();
  }
  return out;
}

RegisteredMap build_registered_map(const GridSpec& spec, const Rig& rig,
                                   const std::vector<ViewRanges>& views,
                                   const std::vector<int>& stop_of_view, const SensorModel& model,
                                   const MapOptions& options, const RegisterParams& params,
                                   const ProgressFn& progress) {
  if (views.size() != stop_of_view.size())
    throw InputError("register", 0, "stops",
                     std::to_string(views.size()) + " views but " +
                         std::to_string(stop_of_view.size()) + " stop numbers");
  params.validate();
  options.validate();
  spec.validate("map grid");
  MapOptions raw = options;  // the growing map and the partial maps: one pass of raw evidence
  raw.consistency_pass = false;

  RegisteredMap out;
  DenseGrid<float> growing(spec, 0.0f);
  Pose correction = Pose::Identity();
  std::size_t first = 0;
  while (first < views.size()) {
    std::size_t end = first;
    while (end < views.size() && stop_of_view[end] == stop_of_view[first]) ++end;
    StopRegistration stop;
    stop.stop = stop_of_view[first];
    for (std::size_t v = first; v < end; ++v) stop.view_ids.push_back(views[v].view_id);
    stop.first_guess = correction;
    const auto start = std::chrono::steady_clock::now();
    if (!out.stops.empty()) {
      DenseGrid<float> partial(spec, 0.0f);
      for (std::size_t v = first; v < end; ++v)
        add_view_evidence(partial, views[v], rig, model, raw);
      const PartialSamples samples = prepare_samples(partial, params);
      if (samples.points.size() >= 6) {
        const RegistrationTarget target(growing, params);
        const RegisterResult r = register_samples(target, samples, correction, params);
        correction = r.T_working_partial;
        stop.registered = true;
        stop.converged = r.converged;
        stop.iterations = r.iterations;
        for (const WeakDirection& w : r.weak) stop.weak.push_back(w.name);
      }
      stop.samples = samples.points.size();
    }
    stop.correction = correction;
    stop.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (std::size_t v = first; v < end; ++v) {
      out.corrected.push_back(transformed(views[v], correction));
      add_view_evidence(growing, out.corrected.back(), rig, model, raw);
    }
    out.stops.push_back(std::move(stop));
    if (progress) progress("register stops", end, views.size());
    first = end;
  }
  out.grid = build_map_from_ranges(spec, rig, out.corrected, model, options, progress, &out.stats);
  return out;
}

}  // namespace evg::mapper
