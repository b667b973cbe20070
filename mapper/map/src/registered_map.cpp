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

namespace {

// One stop's views: [first, end) of the views.
struct StopSpan {
  std::size_t first = 0, end = 0;
};

// The mean of two corrections (translations averaged, rotations halfway by slerp): the two
// neighbours' predictions of a stop's correction, each with the same stated error.
Pose mean_pose(const Pose& a, const Pose& b) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Pose out = Pose::Identity();
  out.linear() = qa.slerp(0.5, qb).normalized().toRotationMatrix();
  out.translation() = 0.5 * (a.translation() + b.translation());
  return out;
}

// The hits of every stop but `skip`, concatenated.
std::vector<Vec3> hits_except(const std::vector<std::vector<Vec3>>& hits_of_stop,
                              std::size_t skip) {
  std::size_t n = 0;
  for (std::size_t s = 0; s < hits_of_stop.size(); ++s)
    if (s != skip) n += hits_of_stop[s].size();
  std::vector<Vec3> out;
  out.reserve(n);
  for (std::size_t s = 0; s < hits_of_stop.size(); ++s)
    if (s != skip) out.insert(out.end(), hits_of_stop[s].begin(), hits_of_stop[s].end());
  return out;
}

// Registers a stop's `samples` against `working` (hits, map frame) from `guess`, pulled toward
// it by `prior` when given.
RegisterResult register_on_hits(const std::vector<Vec3>& working, const PartialSamples& samples,
                                const Pose& guess, const GridSpec& spec,
                                const RegisterParams& params, const MotionPrior* prior) {
  // Point to plane holds only what the surfaces fix, and the odometry the rest. With the
  // odometry's prior the first guess lies well inside the planes' basin (a coarsest voxel of
  // 32 cm against errors of centimetres), so they start there; without it the hit map first
  // brings the stop into that basin (docs/registration.md).
  if (params.residual == Residual::kPointToPlane && prior)
    return register_samples(PlaneTarget(working, spec, params.levels), samples, guess, params,
                            prior);
  const RegistrationTarget target(hit_map(spec, working), params);
  return params.residual == Residual::kPointToPlane
             ? register_samples(target, PlaneTarget(working, spec, params.levels), samples, guess,
                                params, prior)
             : register_samples(target, samples, guess, params, prior);
}

void record(StopRegistration& stop, const RegisterResult& r) {
  stop.registered = true;
  stop.converged = r.converged;
  stop.iterations = r.iterations;
  stop.weak.clear();
  for (const WeakDirection& w : r.weak) stop.weak.push_back(w.name);
}

// A stop's hits with its views moved by `correction`, map frame.
std::vector<Vec3> hits_of(const std::vector<ViewRanges>& views, const StopSpan& span,
                          const Pose& correction, const GridSpec& spec, const SensorModel& model) {
  std::vector<Vec3> hits;
  for (std::size_t v = span.first; v < span.end; ++v) {
    const std::vector<Vec3> h = stereo_hits({transformed(views[v], correction)}, spec, model);
    hits.insert(hits.end(), h.begin(), h.end());
  }
  return hits;
}

void check_sweeps(int sweeps) {
  if (sweeps < 0 || sweeps > kMaxRefineSweeps)
    throw InputError(
        "register", 0, "refine_sweeps",
        "must be 0 to " + std::to_string(kMaxRefineSweeps) + ", got " + std::to_string(sweeps));
}

// The stops' spans: consecutive views with the same stop number.
std::vector<StopSpan> stop_spans(const std::vector<int>& stop_of_view) {
  std::vector<StopSpan> spans;
  for (std::size_t v = 0; v < stop_of_view.size(); ++v)
    if (v == 0 || stop_of_view[v] != stop_of_view[v - 1])
      spans.push_back({v, v + 1});
    else
      ++spans.back().end;
  return spans;
}

}  // namespace

void refine_stops(const GridSpec& spec, const std::vector<ViewRanges>& views,
                  const std::vector<int>& stop_of_view, const SensorModel& model,
                  const RegisterParams& params, int sweeps, std::vector<StopRegistration>& stops,
                  const ProgressFn& progress, const OdometryPrior& odometry) {
  check_sweeps(sweeps);
  if (sweeps == 0) return;
  if (views.size() != stop_of_view.size())
    throw InputError("register", 0, "stops",
                     std::to_string(views.size()) + " views but " +
                         std::to_string(stop_of_view.size()) + " stop numbers");
  const std::vector<StopSpan> spans = stop_spans(stop_of_view);
  if (spans.size() != stops.size())
    throw InputError("register", 0, "stops",
                     std::to_string(spans.size()) + " stops in the views but " +
                         std::to_string(stops.size()) + " registrations");
  const bool use_prior = odometry.sigma != Vec6::Zero();
  if (use_prior && odometry.rig_position.size() != views.size())
    throw InputError("register", 0, "odometry.rig_position",
                     std::to_string(views.size()) + " views but " +
                         std::to_string(odometry.rig_position.size()) + " rig positions");
  params.validate();
  const std::size_t n_stops = stops.size();
  std::vector<std::vector<Vec3>> hits_of_stop;  // each stop's, moved by its correction
  std::vector<PartialSamples> samples_of_stop;  // each stop's, its reported frame
  for (std::size_t s = 0; s < n_stops; ++s) {
    hits_of_stop.push_back(hits_of(views, spans[s], stops[s].correction, spec, model));
    samples_of_stop.push_back(
        prepare_hit_samples(hits_of(views, spans[s], Pose::Identity(), spec, model), spec, params));
  }
  for (int sweep = 0; sweep < sweeps && n_stops > 1; ++sweep) {
    for (std::size_t step = 1; step < n_stops; ++step) {
      const std::size_t s = sweep % 2 == 0 ? step : n_stops - step;
      StopRegistration& stop = stops[s];
      const PartialSamples& samples = samples_of_stop[s];
      if (samples.points.size() < 6) continue;
      const auto start = std::chrono::steady_clock::now();
      Pose guess = stop.correction;
      MotionPrior prior{odometry.sigma, Vec3::Zero()};
      if (use_prior) {
        const Vec3 here = odometry.rig_position[spans[s].first];
        auto from = [&](std::size_t j) {
          return same_error_at(stops[j].correction, odometry.rig_position[spans[j].first], here);
        };
        guess = from(s - 1);
        if (s + 1 < n_stops) {
          guess = mean_pose(guess, from(s + 1));
          prior.sigma /= std::sqrt(2.0);
        }
        prior.centre = here;
      }
      const RegisterResult r = register_on_hits(hits_except(hits_of_stop, s), samples, guess, spec,
                                                params, use_prior ? &prior : nullptr);
      stop.correction = r.T_working_partial;
      record(stop, r);
      hits_of_stop[s] = hits_of(views, spans[s], stop.correction, spec, model);
      stop.seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (progress)
        progress("refine sweeps", std::size_t(sweep) * (n_stops - 1) + step,
                 std::size_t(sweeps) * (n_stops - 1));
    }
  }
}

RegisteredMap build_registered_map(const GridSpec& spec, const Rig& rig,
                                   const std::vector<ViewRanges>& views,
                                   const std::vector<int>& stop_of_view, const SensorModel& model,
                                   const MapOptions& options, const RegisterParams& params,
                                   const ProgressFn& progress, const OdometryPrior& odometry,
                                   SamplesFrom samples_from, int refine_sweeps) {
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
  check_sweeps(refine_sweeps);  // before any work
  if (refine_sweeps > 0 && !from_hits)
    throw InputError("register", 0, "refine_sweeps",
                     "the sweeps register against the other stops' hits: they need the stereo "
                     "hits as samples");
  RegisteredMap out;
  DenseGrid<float> growing(from_hits ? GridSpec{{1, 1, 1}, spec.cell_size, spec.origin} : spec,
                           0.0f);
  const std::vector<StopSpan> spans = stop_spans(stop_of_view);
  auto register_against = [&](const std::vector<Vec3>& working, const PartialSamples& samples,
                              const Pose& guess, const MotionPrior* prior) {
    return from_hits ? register_on_hits(working, samples, guess, spec, params, prior)
                     : register_samples(RegistrationTarget(growing, params), samples, guess, params,
                                        prior);
  };
  std::vector<Vec3> growing_hits;  // with kHits: the corrected stops' hits, map frame
  Pose correction = Pose::Identity();
  Vec3 previous_rig = Vec3::Zero();
  for (const StopSpan& span : spans) {
    const std::size_t first = span.first, end = span.end;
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
        const RegisterResult r =
            register_against(growing_hits, samples, correction, use_prior ? &prior : nullptr);
        correction = r.T_working_partial;
        record(stop, r);
      }
      stop.samples = samples.points.size();
    }
    stop.correction = correction;
    stop.sequential_correction = correction;
    if (use_prior) previous_rig = odometry.rig_position[first];
    stop.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (from_hits) {
      const std::vector<Vec3> hits = hits_of(views, span, correction, spec, model);
      growing_hits.insert(growing_hits.end(), hits.begin(), hits.end());
    } else {
      for (std::size_t v = first; v < end; ++v)
        add_view_evidence(growing, transformed(views[v], correction), rig, model, raw);
    }
    out.stops.push_back(std::move(stop));
    if (progress) progress("register stops", end, views.size());
  }
  growing_hits = {};
  refine_stops(spec, views, stop_of_view, model, params, refine_sweeps, out.stops, progress,
               odometry);
  const std::size_t n_stops = out.stops.size();
  for (std::size_t s = 0; s < n_stops; ++s)
    for (std::size_t v = spans[s].first; v < spans[s].end; ++v)
      out.corrected.push_back(transformed(views[v], out.stops[s].correction));
  out.grid = build_map_from_ranges(spec, rig, out.corrected, model, options, progress, &out.stats);
  return out;
}

}  // namespace evg::mapper
