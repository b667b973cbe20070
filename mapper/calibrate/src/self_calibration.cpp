#include "evg/calibrate/self_calibration.hpp"

#include <algorithm>
#include <cmath>

#include "evg/core/error.hpp"
#include "evg/stereo/stereo.hpp"
#include "pick_views.hpp"

namespace evg::mapper {
namespace {

std::vector<RigCorrespondence> gather(const io::Dataset& dataset, const Rig& rig,
                                      const std::vector<std::size_t>& views,
                                      const SelfCalibrationParams& params, std::size_t round,
                                      const ProgressFn& progress) {
  const StereoRanger ranger(rig, params.stereo);
  // Wall feet and door bottoms lie within a few cm of the floor too; as the rig improves, the
  // floor points' heights tighten, and so can the band that tells them from the rest.
  SelfCalibrationParams round_params = params;
  round_params.floor_band_m =
      std::max(params.floor_band_min_m, params.floor_band_m / std::pow(3.0, double(round)));
  std::vector<RigCorrespondence> obs;
  for (std::size_t k = 0; k < views.size(); ++k) {
    const io::ViewRecord& v = dataset.views[views[k]];
    const auto raw = read_textured_images(dataset, views[k], ranger.cameras());
    const MatchView view = ranger.prepare(raw, v.T_world_rig);
    const auto features = ranger.match(view);
    auto found = find_correspondences(rig, view, ranger.setup(), features, v.T_world_rig,
                                      dataset.floor_z, round_params);
    obs.insert(obs.end(), std::make_move_iterator(found.begin()),
               std::make_move_iterator(found.end()));
    if (progress)
      progress("self-calibration round " + std::to_string(round + 1), round * views.size() + k + 1,
               std::size_t(params.rounds) * views.size());
  }
  return obs;
}

}  // namespace

void SelfCalibrationParams::validate(const std::string& where) const {
  auto bad = [&](const char* key, const std::string& why) { throw InputError(where, 0, key, why); };
  if (views < 1 || views > 100000) bad("views", "must be in 1..100000");
  if (features_per_view < 1) bad("features_per_view", "must be positive");
  if (rounds < 1 || rounds > 10) bad("rounds", "must be in 1..10");
  if (search_radius_px < 1 || search_radius_px > 10) bad("search_radius_px", "must be in 1..10");
  if (!(distinct_ratio > 0 && distinct_ratio <= 1)) bad("distinct_ratio", "must be in (0, 1]");
  if (!(cost_quantile > 0 && cost_quantile <= 1)) bad("cost_quantile", "must be in (0, 1]");
  if (!(huber_px > 0 && std::isfinite(huber_px))) bad("huber_px", "must be positive");
  if (!(prior_px > 0 && std::isfinite(prior_px))) bad("prior_px", "must be positive");
  if (iterations < 1 || iterations > 1000) bad("iterations", "must be in 1..1000");
  if (!(floor_band_m >= 0 && std::isfinite(floor_band_m))) bad("floor_band_m", "must be >= 0");
  if (!(floor_band_min_m >= 0 && floor_band_min_m <= floor_band_m))
    bad("floor_band_min_m", "must be in 0..floor_band_m");
  if (!(floor_sigma_m >= 0 && std::isfinite(floor_sigma_m))) bad("floor_sigma_m", "must be >= 0");
  stereo.validate(where + ".stereo");
}

SelfCalibration self_calibrate(const io::Dataset& dataset, const SelfCalibrationParams& params,
                               const ProgressFn& progress) {
  params.validate();
  const auto views = detail::pick_views(dataset, params.views, false, params.spread_headings);
  SelfCalibration out;
  out.views = int(views.size());
  out.view_indices = views;
  Rig rig = dataset.rig;
  for (int round = 0; round < params.rounds; ++round) {
    const auto obs = gather(dataset, rig, views, params, std::size_t(round), progress);
    // Always relative to the reported rig, so the prior keeps weak directions where it was and
    // rounds cannot drift; the correspondences, found with the round's rig, are raw pixels.
    RigRefinement r = refine_rig(dataset.rig, obs, params);
    if (round == 0) out.rms_per_round_px.push_back(r.rms_before_px);
    out.rms_per_round_px.push_back(r.rms_after_px);
    rig = r.rig;
    out.refinement = std::move(r);
  }
  return out;
}

}  // namespace evg::mapper
