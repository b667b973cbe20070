// The guard on self-calibration: the tolerance on the corrections, then the cameras' agreement
// on views the fit did not use, with the reported and with the fitted rig.
#include "evg/calibrate/rig_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "evg/core/error.hpp"
#include "evg/stereo/stereo.hpp"
#include "pick_views.hpp"

namespace evg::mapper {
namespace {

constexpr int kGridX = 41, kGridY = 31;  // the simulator's residual grid (docs/simulate.md)

std::string format_px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string format_fraction(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

}  // namespace

double correction_size_px(const RigCamera& reported, const RigCamera& corrected) {
  const CameraModel& raw = reported.model;
  const CameraModel ideal = reported.model.undistorted();
  const Mat3 R_reported_corrected =
      reported.T_rig_camera.linear().transpose() * corrected.T_rig_camera.linear();
  double worst = 0.0;
  for (int j = 0; j < kGridY; ++j)
    for (int i = 0; i < kGridX; ++i) {
      const Vec2 pixel(-0.5 + raw.width * double(i) / (kGridX - 1),
                       -0.5 + raw.height * double(j) / (kGridY - 1));
      const auto believed = ideal.project(reported.model.ray(pixel));
      const auto moved = ideal.project(R_reported_corrected * corrected.model.ray(pixel));
      if (!believed || !moved) return HUGE_VAL;  // a wildly different model: unbounded
      worst = std::max(worst, (*believed - *moved).norm());
    }
  return worst;
}

void RigCheckParams::validate(const std::string& where) const {
  auto bad = [&](const char* key, const std::string& why) { throw InputError(where, 0, key, why); };
  if (!(tolerance_px >= 0 && std::isfinite(tolerance_px))) bad("tolerance_px", "must be >= 0");
  if (views < 1 || views > 100000) bad("views", "must be in 1..100000");
  if (!(floor_tolerance_m > 0 && std::isfinite(floor_tolerance_m)))
    bad("floor_tolerance_m", "must be positive");
}

std::vector<std::size_t> check_views(const io::Dataset& dataset,
                                     const std::vector<std::size_t>& used, int count) {
  std::vector<std::size_t> free;
  for (std::size_t i = 0; i < dataset.views.size(); ++i) {
    const io::ViewRecord& v = dataset.views[i];
    if (v.kind == io::ViewKind::kGround && !v.textured.empty() &&
        std::find(used.begin(), used.end(), i) == used.end())
      free.push_back(i);
  }
  std::vector<std::size_t> out;
  const std::size_t n = std::min<std::size_t>(free.size(), std::size_t(std::max(count, 0)));
  if (n == 0) return out;
  // One view from each of n even shares of the run, the k-th one k views into its share: the
  // views of a stop are its headings in turn, so a fixed place in every share (what the fit's
  // views are) would see one or two headings only; a corridor's side walls, say.
  const std::size_t share = free.size() / n;
  for (std::size_t k = 0; k < n; ++k) out.push_back(free[k * free.size() / n + k % share]);
  return out;
}

RigAgreement measure_agreement(const Rig& rig, const std::vector<CheckShot>& shots, double floor_z,
                               const SelfCalibrationParams& params, const RigCheckParams& check,
                               const ProgressFn& progress) {
  const StereoRanger ranger(rig, params.stereo);
  RigAgreement a;
  std::vector<float> costs;
  for (std::size_t k = 0; k < shots.size(); ++k) {
    const auto features = ranger.match(ranger.prepare(shots[k].raw, shots[k].T_world_rig));
    for (const RangedFeature& f : features) {
      if (f.best < 0) continue;
      ++a.features;
      costs.push_back(f.costs[f.best]);
      if (f.costs[f.best] <= params.distinct_ratio * runner_up_cost(f, 3)) ++a.distinct;
      const Vec3 p = f.origin_world + double(f.best_range()) * f.direction_world;
      if (std::abs(p.z() - floor_z) <= check.floor_tolerance_m) ++a.at_floor;
    }
    ++a.views;
    if (progress) progress("rig check", k + 1, shots.size());
  }
  if (!costs.empty()) {
    const auto mid = costs.begin() + std::ptrdiff_t(costs.size() / 2);
    std::nth_element(costs.begin(), mid, costs.end());
    a.median_cost = *mid;
  }
  return a;
}

RigChoice decide_rig(const Rig& reported, const Rig& fitted, const std::vector<CheckShot>& shots,
                     double floor_z, const SelfCalibrationParams& params,
                     const RigCheckParams& check, const ProgressFn& progress,
                     const std::string& shots_are) {
  check.validate();
  if (fitted.size() != reported.size() || reported.size() == 0)
    throw InputError("rig check", 0, "rig", "the fitted and the reported rig differ in cameras");
  RigChoice c;
  c.tolerance_px = check.tolerance_px;
  std::size_t worst = 0;
  for (std::size_t i = 0; i < reported.size(); ++i) {
    c.correction_px.push_back(correction_size_px(reported.cameras[i], fitted.cameras[i]));
    if (c.correction_px[i] > c.correction_px[worst]) worst = i;
  }
  // The check runs whatever the tolerance says, so the record shows both.
  if (!shots.empty()) {
    c.reported = measure_agreement(reported, shots, floor_z, params, check, progress);
    c.fitted = measure_agreement(fitted, shots, floor_z, params, check, progress);
  }
  const std::string scores =
      shots.empty()
          ? std::string()
          : " (on " + std::to_string(shots.size()) + " " + shots_are + ": median match cost " +
                format_px(c.fitted.median_cost) + " fitted, " + format_px(c.reported.median_cost) +
                " reported; at the floor height " + format_fraction(c.fitted.floor_fraction()) +
                " fitted, " + format_fraction(c.reported.floor_fraction()) + " reported)";
  // Every test that fails is named, so the record says all that is wrong with a fit.
  std::vector<std::string> failed;
  if (check.tolerance_px > 0 && c.correction_px[worst] > check.tolerance_px)
    failed.push_back("the fit moves " + reported.cameras[worst].name + "'s image by " +
                     format_px(c.correction_px[worst]) + " px, beyond the tolerance of " +
                     format_px(check.tolerance_px) + " px");
  if (shots.empty()) {
    failed.push_back("there is no view to check the fit on");
  } else {
    // Both must hold: the matches see the cameras' relative geometry, the floor what the
    // matches cannot see; a fit better at one and worse at the other has moved along a weak
    // direction.
    if (!(c.fitted.median_cost < c.reported.median_cost))
      failed.push_back("the fitted rig makes the cameras agree no better");
    if (!(c.fitted.floor_fraction() >= c.reported.floor_fraction()))
      failed.push_back("the fitted rig puts fewer ranges at the floor height");
  }
  c.kept_fitted = failed.empty();
  if (c.kept_fitted) {
    c.reason =
        "the fitted rig makes the cameras agree better and puts at least as many ranges "
        "at the floor height";
  } else {
    c.reason = failed[0];
    for (std::size_t i = 1; i < failed.size(); ++i) c.reason += "; " + failed[i];
  }
  c.reason += scores;
  return c;
}

std::vector<std::size_t> self_calibration_views(const io::Dataset& dataset,
                                                const SelfCalibrationParams& params) {
  return detail::pick_views(dataset, params.views, false, params.spread_headings);
}

RigChoice choose_rig(const io::Dataset& dataset, const SelfCalibration& fit,
                     const SelfCalibrationParams& params, const RigCheckParams& check,
                     const ProgressFn& progress) {
  check.validate();
  std::vector<std::size_t> views = check_views(dataset, fit.view_indices, check.views);
  // A run too short to leave a view over: the fit's own views, a weaker check (their matches
  // made the fit) that still sees the floor.
  const bool own = views.empty();
  if (own) views = check_views(dataset, {}, check.views);
  std::vector<CheckShot> shots;
  const std::vector<int> cameras = StereoRanger(dataset.rig, params.stereo).cameras();
  for (std::size_t v : views)
    shots.push_back({read_textured_images(dataset, v, cameras), dataset.views[v].T_world_rig});
  RigChoice c =
      decide_rig(dataset.rig, fit.refinement.rig, shots, dataset.floor_z, params, check, progress,
                 own ? "of the fit's own views (none was left over)" : "views the fit did not use");
  c.check_views = std::move(views);
  c.check_on_fit_views = own;
  return c;
}

}  // namespace evg::mapper
