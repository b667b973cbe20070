// Stop-by-stop registration into a growing map, then one map of the corrected views.
#include "evg/map/registered_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "evg/core/error.hpp"
#include "evg/map/stereo_hits.hpp"
#include "evg/register/plane_target.hpp"

namespace evg::mapper {

ViewRanges transformed(const ViewRanges& view, const Pose& T) {
  ViewRanges out = view;
  for (RangedFeature& f : out.features) {
    f.origin_world = T * f.origin_world;
    f.direction_world = (T.linear() * f.direction_world).normalized();
  }
  return out;
}

Vec6 relative_stop_sigma(const io::PoseNoise& n, std::size_t views_per_stop, double floor_m,
                         double floor_rad) {
  const double views = double(std::max<std::size_t>(views_per_stop, 1));
  const double jitter_m2 = 2 * n.jitter_m * n.jitter_m / views;
  const double jitter_r2 = 2 * n.jitter_rad * n.jitter_rad / views;
  const double stop_m2 = 2 * n.stop_m * n.stop_m, stop_r2 = 2 * n.stop_rad * n.stop_rad;
  const double drift_m2 = n.drift_m_per_stop * n.drift_m_per_stop;
  const double drift_r2 = n.drift_rad_per_stop * n.drift_rad_per_stop;
  auto sigma = [](double var, double floor) { return std::max(std::sqrt(var), floor); };
  Vec6 s;
  s << sigma(drift_m2 + stop_m2 + jitter_m2, floor_m),
      sigma(drift_m2 + stop_m2 + jitter_m2, floor_m), sigma(stop_m2 + jitter_m2, floor_m),
      sigma(stop_r2 + jitter_r2, floor_rad), sigma(stop_r2 + jitter_r2, floor_rad),
      sigma(drift_r2 + stop_r2 + jitter_r2, floor_rad);
  return s;
}

Pose same_error_at(const Pose& correction, const Vec3& from, const Vec3& to) {
  Pose out = correction;
  out.translation() = to - correction.linear() * to + (correction * from - from);
  return out;
}

RegisteredMap build_registered_map(const GridSpec& spec, const Rig& rig,
                                   const std::vector<ViewRanges>& views,
                                   const std::vector<int>& stop_of_view, const SensorModel& model,
                                   const MapOptions& options, const RegisterParams& params,
                                   const ProgressFn& progress, const OdometryPrior& odometry,
                                   SamplesFrom samples_from) {
  if (views.size() != stop_of_view.size())
    throw InputError("register", 0, "stops",
                     std::to_string(views.size()) + " views but " +
                         std::to_string(stop_of_view.size()) + " stop numbers");
  params.validate();
  options.validate();
  const bool use_prior = odometry.sigma != Vec6::Zero();
  if (use_prior && !(odometry.sigma.minCoeff() > 0 && odometry.sigma.allFinite()))
    throw InputError("register", 0, "odometry.sigma", "every standard deviation must be positive");
  if (use_prior && odometry.rig_position.size() != views.size())
    throw InputError("register", 0, "odometry.rig_position",
                     std::to_string(views.size()) + " views but " +
                         std::to_string(odometry.rig_position.size()) + " rig positions");
  spec.validate("map grid");
  MapOptions raw = options;  // the growing map and the partial maps: one pass of raw evidence
  raw.consistency_pass = false;

  const bool from_hits = samples_from == SamplesFrom::kHits;
  if (params.residual == Residual::kPointToPlane && !from_hits)
    throw InputError("register", 0, "residual", "point to plane needs the stereo hits");
  RegisteredMap out;
  DenseGrid<float> growing(from_hits ? GridSpec{{1, 1, 1}, spec.cell_size, spec.origin} : spec,
                           0.0f);
  std::vector<Vec3> growing_hits;  // with kHits: the corrected stops' hits, map frame
  Pose correction = Pose::Identity();
  Vec3 previous_rig = Vec3::Zero();
  std::size_t first = 0;
  while (first < views.size()) {
    std::size_t end = first;
    while (end < views.size() && stop_of_view[end] == stop_of_view[first]) ++end;
    StopRegistration stop;
    stop.stop = stop_of_view[first];
    for (std::size_t v = first; v < end; ++v) stop.view_ids.push_back(views[v].view_id);
    if (use_prior && !out.stops.empty())
      correction = same_error_at(correction, previous_rig, odometry.rig_position[first]);
    stop.first_guess = correction;
    const auto start = std::chrono::steady_clock::now();
    if (!out.stops.empty()) {
      const std::vector<ViewRanges> mine(views.begin() + std::ptrdiff_t(first),
                                         views.begin() + std::ptrdiff_t(end));
      PartialSamples samples;
      if (from_hits) {
        samples = prepare_hit_samples(stereo_hits(mine, spec, model), spec, params);
      } else {
        DenseGrid<float> partial(spec, 0.0f);
        for (const ViewRanges& v : mine) add_view_evidence(partial, v, rig, model, raw);
        samples = prepare_samples(partial, params);
      }
      if (samples.points.size() >= 6) {
        const MotionPrior prior{odometry.sigma, use_prior ? odometry.rig_position[first] : Vec3()};
        const MotionPrior* stated = use_prior ? &prior : nullptr;
        const RegistrationTarget target =
            from_hits ? RegistrationTarget(hit_map(spec, growing_hits), params)
                      : RegistrationTarget(growing, params);
        // Point to plane: the hit map brings the stop into the planes' basin; the planes then
        // hold only what the surfaces fix, and the odometry the rest (docs/registration.md).
        const RegisterResult r =
            params.residual == Residual::kPointToPlane
                ? register_samples(target, PlaneTarget(growing_hits, spec, params.levels), samples,
                                   correction, params, stated)
                : register_samples(target, samples, correction, params, stated);
        correction = r.T_working_partial;
        stop.registered = true;
        stop.converged = r.converged;
        stop.iterations = r.iterations;
        for (const WeakDirection& w : r.weak) stop.weak.push_back(w.name);
      }
      stop.samples = samples.points.size();
    }
    stop.correction = correction;
    if (use_prior) previous_rig = odometry.rig_position[first];
    stop.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (std::size_t v = first; v < end; ++v) {
      out.corrected.push_back(transformed(views[v], correction));
      if (from_hits) {
        const std::vector<Vec3> hits = stereo_hits({out.corrected.back()}, spec, model);
        growing_hits.insert(growing_hits.end(), hits.begin(), hits.end());
      } else {
        add_view_evidence(growing, out.corrected.back(), rig, model, raw);
      }
    }
    out.stops.push_back(std::move(stop));
    if (progress) progress("register stops", end, views.size());
    first = end;
  }
  out.grid = build_map_from_ranges(spec, rig, out.corrected, model, options, progress, &out.stats);
  return out;
}

}  // namespace evg::mapper
