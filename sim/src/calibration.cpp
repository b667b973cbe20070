#include "evg/sim/calibration.hpp"

#include <algorithm>
#include <cmath>

#include "evg/core/error.hpp"
#include "evg/sim/simulate_random.hpp"

namespace evg::sim {
namespace {

/// A calibration error of one camera, in units that each move a pixel by about one px.
struct CalibrationError {
  double k1 = 0, focal = 0, cx = 0, cy = 0;
  Vec3 rotation = Vec3::Zero();  ///< rotation vector in the optical frame [rad]
};

RigCamera apply_error(const RigCamera& truth, const CalibrationError& e, double scale) {
  RigCamera r = truth;
  const double f = truth.model.fx;
  // Image corner radius in normalised coordinates: where k1 and focal errors act most.
  const double rx = 0.5 * truth.model.width / f, ry = 0.5 * truth.model.height / f;
  const double r_corner = std::hypot(rx, ry);
  r.model.k1 += scale * e.k1 / (f * r_corner * r_corner * r_corner);
  const double df = scale * e.focal / r_corner;
  r.model.fx += df;
  r.model.fy += df * truth.model.fy / truth.model.fx;
  r.model.cx += scale * e.cx;
  r.model.cy += scale * e.cy;
  const Vec3 rot = scale * e.rotation / f;
  if (rot.norm() > 0)
    r.T_rig_camera.linear() = truth.T_rig_camera.linear() *
                              Eigen::AngleAxisd(rot.norm(), rot.normalized()).toRotationMatrix();
  return r;
}

/// Scale of `e` whose measured residual is `target` (the residual grows monotonically with it).
double solve_scale(const RigCamera& truth, const CalibrationError& e, double target) {
  auto residual = [&](double s) {
    return rectification_residual_px(truth, apply_error(truth, e, s));
  };
  double lo = 0.0, hi = 1.0;
  while (residual(hi) < target && hi < 1e6) hi *= 2.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (residual(mid) < target ? lo : hi) = mid;
  }
  return lo;  // the side that stays within the target
}

}  // namespace

TrueCameras draw_true_cameras(const Rig& nominal, const ImperfectionParams& p, std::uint64_t seed) {
  p.validate();
  TrueCameras out;
  out.rig = nominal;
  for (std::size_t i = 0; i < nominal.size(); ++i) {
    // Every draw is made whether or not it is switched on, so a switch changes only its own value.
    SeededStream rng(derive_seed(seed, {kStreamCameras, i}));
    RigCamera& cam = out.rig.cameras[i];
    const double k1 = rng.uniform(-p.k1_max, p.k1_max);
    const double dcx = rng.uniform(-p.principal_offset_px, p.principal_offset_px);
    const double dcy = rng.uniform(-p.principal_offset_px, p.principal_offset_px);
    Vec3 rot;
    for (int a = 0; a < 3; ++a) rot[a] = rng.uniform(-p.misalignment_rad, p.misalignment_rad);
    Vec3 gamma;
    for (int c = 0; c < 3; ++c) gamma[c] = rng.uniform(1.0 - p.gamma_spread, 1.0 + p.gamma_spread);
    const double blur_x = rng.uniform(0.0, p.blur_px), blur_y = rng.uniform(0.0, p.blur_px);
    if (p.distortion) cam.model.k1 = k1;
    if (p.principal_offset) {
      cam.model.cx += dcx;
      cam.model.cy += dcy;
    }
    if (p.misalignment && rot.norm() > 0)
      cam.T_rig_camera.linear() =
          cam.T_rig_camera.linear() *
          Eigen::AngleAxisd(rot.norm(), rot.normalized()).toRotationMatrix();
    io::CameraImperfections r;
    if (p.gamma) r.gamma = gamma;
    if (p.noise) r.noise_sigma = p.noise_sigma;
    if (p.blur) {
      r.blur_x_px = blur_x;
      r.blur_y_px = blur_y;
    }
    out.response.push_back(r);
  }
  return out;
}

double rectification_residual_px(const RigCamera& truth, const RigCamera& reported, int samples_x,
                                 int samples_y) {
  const CameraModel& raw = truth.model;
  const CameraModel ideal = reported.model.undistorted();
  const Mat3 R_reported_true =
      reported.T_rig_camera.linear().transpose() * truth.T_rig_camera.linear();
  double worst = 0.0;
  for (int j = 0; j < samples_y; ++j) {
    for (int i = 0; i < samples_x; ++i) {
      const Vec2 pixel(-0.5 + raw.width * double(i) / (samples_x - 1),
                       -0.5 + raw.height * double(j) / (samples_y - 1));
      const auto believed = ideal.project(reported.model.ray(pixel));
      const auto actual = ideal.project(R_reported_true * raw.ray(pixel));
      if (!believed || !actual) return 1e9;  // a wildly wrong model: treat as unbounded
      worst = std::max(worst, (*believed - *actual).norm());
    }
  }
  return worst;
}

ReportedCalibration report_calibration(const Rig& truth, double bound_px, std::uint64_t seed) {
  if (!(bound_px >= 0) || !std::isfinite(bound_px))
    throw InputError("imperfections", 0, "calibration_residual_px", "must be a finite value >= 0");
  ReportedCalibration out;
  out.rig = truth;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    SeededStream rng(derive_seed(seed, {kStreamCalibration, i}));
    CalibrationError e;
    e.k1 = rng.normal();
    e.focal = rng.normal();
    e.cx = rng.normal();
    e.cy = rng.normal();
    for (int a = 0; a < 3; ++a) e.rotation[a] = rng.normal();
    const double target = bound_px * rng.uniform(0.75, 1.0);
    if (target > 0)
      out.rig.cameras[i] =
          apply_error(truth.cameras[i], e, solve_scale(truth.cameras[i], e, target));
    out.residual_px.push_back(rectification_residual_px(truth.cameras[i], out.rig.cameras[i]));
    out.max_residual_px = std::max(out.max_residual_px, out.residual_px.back());
  }
  return out;
}

}  // namespace evg::sim
