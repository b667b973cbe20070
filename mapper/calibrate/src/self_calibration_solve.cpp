// Bundle adjustment of the rig's cameras over trinocular correspondences: Levenberg-Marquardt
// with the points eliminated by the Schur complement, Huber weights, a weak prior on every
// correction and a strong one on the unobservable gauge (common rotation, common focal).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "evg/calibrate/self_calibration.hpp"
#include "evg/core/error.hpp"

namespace evg::mapper {
namespace {

constexpr int kPerCamera = 5;  // rotation (3), focal, k1

using VecC = Eigen::Matrix<double, kPerCamera, 1>;
using Mat23 = Eigen::Matrix<double, 2, 3>;
using Mat2C = Eigen::Matrix<double, 2, kPerCamera>;

double corner_radius(const CameraModel& m) {
  return std::hypot(0.5 * m.width / m.fx, 0.5 * m.height / m.fx);
}

CameraCorrection to_correction(const VecC& u) {
  CameraCorrection c;
  c.rotation_px = u.head<3>();
  c.focal_px = u[3];
  c.k1_px = u[4];
  return c;
}

/// Raw pixel of p_rig in `camera`; nullopt behind it.
std::optional<Vec2> project(const RigCamera& camera, const Vec3& p_rig) {
  return camera.model.project(camera.T_rig_camera.inverse() * p_rig);
}

struct Problem {
  const Rig& base;
  const std::vector<RigCorrespondence>& obs;
  const SelfCalibrationParams& params;
  std::vector<int> gauge;  ///< correction components whose mean over cameras is held at 0
  int ncam() const { return int(base.size()); }
};

/// Floor residual of a point, in units of floor_sigma_m (0 if the point has no known height).
double floor_residual(const RigCorrespondence& o, const Vec3& p, const SelfCalibrationParams& q) {
  if (!o.on_floor || q.floor_sigma_m <= 0) return 0.0;
  return (o.floor_normal_rig.dot(p) + o.floor_offset_m) / q.floor_sigma_m;
}

/// Per-camera corrected rig for a stacked parameter vector.
Rig corrected(const Rig& base, const Eigen::VectorXd& u) {
  Rig r = base;
  for (int c = 0; c < int(base.size()); ++c)
    r.cameras[c] =
        apply_correction(base.cameras[c], to_correction(u.segment<kPerCamera>(kPerCamera * c)));
  return r;
}

double huber_weight(double residual_norm, double k) {
  return residual_norm <= k ? 1.0 : k / residual_norm;
}

double huber_cost(double residual_norm, double k) {
  return residual_norm <= k ? 0.5 * residual_norm * residual_norm : k * (residual_norm - 0.5 * k);
}

/// Robust cost of one correspondence with the rig `r` and point p; large if it falls behind.
// The floor term is redescending (Cauchy, scale kFloorScale sigmas): points that only lie near
// the floor (a wall's foot, a door's bottom edge) must not pull the rig, as Huber would let them.
constexpr double kFloorScale = 2.0;

double floor_weight(double r) { return 1.0 / (1.0 + (r / kFloorScale) * (r / kFloorScale)); }

double floor_cost(double r) {
  return 0.5 * kFloorScale * kFloorScale * std::log1p((r / kFloorScale) * (r / kFloorScale));
}

double point_cost(const Rig& r, const RigCorrespondence& o, const Vec3& p,
                  const SelfCalibrationParams& q) {
  const double k = q.huber_px;
  double cost = floor_cost(floor_residual(o, p, q));
  for (std::size_t i = 0; i < o.cameras.size(); ++i) {
    const auto px = project(r.cameras[o.cameras[i]], p);
    cost += px ? huber_cost((*px - o.raw_pixels[i]).norm(), k) : 1e6;
  }
  return cost;
}

constexpr double kGauge = 1e4;

double prior_cost(const Eigen::VectorXd& u, const Problem& pb) {
  double cost = 0.5 * u.squaredNorm() / (pb.params.prior_px * pb.params.prior_px);
  for (int a : pb.gauge) {
    double mean = 0;
    for (int c = 0; c < pb.ncam(); ++c) mean += u[kPerCamera * c + a];
    cost += 0.5 * kGauge * mean * mean;
  }
  return cost;
}

/// Normal equations of the prior and gauge terms, added to H and g.
void add_prior(const Eigen::VectorXd& u, const Problem& pb, Eigen::MatrixXd& H,
               Eigen::VectorXd& g) {
  const double w = 1.0 / (pb.params.prior_px * pb.params.prior_px);
  H.diagonal().array() += w;
  g += w * u;
  for (int a : pb.gauge) {
    Eigen::VectorXd row = Eigen::VectorXd::Zero(u.size());
    for (int c = 0; c < pb.ncam(); ++c) row[kPerCamera * c + a] = 1.0;
    H += kGauge * row * row.transpose();
    g += kGauge * row * row.dot(u);
  }
}

/// d(raw pixel)/d(p_rig) by central differences; false if a probe falls behind the camera.
bool point_jacobian(const RigCamera& camera, const Vec3& p, Mat23& J) {
  const double h = 1e-6 * std::max(1.0, p.norm());
  for (int a = 0; a < 3; ++a) {
    Vec3 d = Vec3::Zero();
    d[a] = h;
    const auto plus = project(camera, p + d), minus = project(camera, p - d);
    if (!plus || !minus) return false;
    J.col(a) = (*plus - *minus) / (2 * h);
  }
  return true;
}

/// Residual of observation i and its Jacobians in the point and in the camera's correction.
bool linearise(const Rig& base, const Eigen::VectorXd& u, const RigCorrespondence& o, int i,
               const Vec3& p, Vec2& r, Mat23& Jp, Mat2C& Jc) {
  const int cam = o.cameras[i];
  const VecC uc = u.segment<kPerCamera>(kPerCamera * cam);
  const RigCamera camera = apply_correction(base.cameras[cam], to_correction(uc));
  const auto px = project(camera, p);
  if (!px) return false;
  r = *px - o.raw_pixels[i];
  if (!point_jacobian(camera, p, Jp)) return false;
  constexpr double hc = 1e-3;
  for (int a = 0; a < kPerCamera; ++a) {
    VecC d = VecC::Zero();
    d[a] = hc;
    const auto plus = project(apply_correction(base.cameras[cam], to_correction(uc + d)), p);
    const auto minus = project(apply_correction(base.cameras[cam], to_correction(uc - d)), p);
    if (!plus || !minus) return false;
    Jc.col(a) = (*plus - *minus) / (2 * hc);
  }
  return true;
}

/// The floor term's normal equations for the point.
void add_floor(const RigCorrespondence& o, const Vec3& p, const SelfCalibrationParams& q,
               Eigen::Matrix3d& H, Vec3& g) {
  if (!o.on_floor || q.floor_sigma_m <= 0) return;
  const double r = floor_residual(o, p, q);
  const Vec3 J = o.floor_normal_rig / q.floor_sigma_m;
  const double w = floor_weight(r);
  H += w * J * J.transpose();
  g += w * J * r;
}

/// Gauss-Newton on the points alone, cameras fixed (the starting points and each LM step's
/// refresh).
Vec3 triangulate(const Rig& r, const RigCorrespondence& o, Vec3 p, const SelfCalibrationParams& q) {
  const double k = q.huber_px;
  for (int it = 0; it < 5; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Vec3 g = Vec3::Zero();
    add_floor(o, p, q, H, g);
    for (std::size_t i = 0; i < o.cameras.size(); ++i) {
      const RigCamera& camera = r.cameras[o.cameras[i]];
      const auto px = project(camera, p);
      if (!px) return p;
      const Vec2 res = *px - o.raw_pixels[i];
      Mat23 J;
      if (!point_jacobian(camera, p, J)) return p;
      const double w = huber_weight(res.norm(), k);
      H += w * J.transpose() * J;
      g += w * J.transpose() * res;
    }
    const Vec3 step = (H + 1e-9 * Eigen::Matrix3d::Identity()).ldlt().solve(-g);
    p += step;
    if (step.norm() < 1e-9 * std::max(1.0, p.norm())) break;
  }
  return p;
}

double total_cost(const Problem& pb, const Eigen::VectorXd& u, const std::vector<Vec3>& points) {
  const Rig r = corrected(pb.base, u);
  double cost = prior_cost(u, pb);
  for (std::size_t f = 0; f < pb.obs.size(); ++f)
    cost += point_cost(r, pb.obs[f], points[f], pb.params);
  return cost;
}

/// One damped step: the reduced camera system, solved, then every point updated.
void lm_step(const Problem& pb, const Eigen::VectorXd& u, const std::vector<Vec3>& points,
             double lambda, Eigen::VectorXd& du, std::vector<Vec3>& dp) {
  const int n = kPerCamera * pb.ncam();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  add_prior(u, pb, S, b);
  std::vector<Eigen::Matrix3d> Hpp_inv(pb.obs.size());
  std::vector<Eigen::MatrixXd> Hpc(pb.obs.size());
  std::vector<Vec3> gp(pb.obs.size());
  for (std::size_t f = 0; f < pb.obs.size(); ++f) {
    const RigCorrespondence& o = pb.obs[f];
    Eigen::Matrix3d Hpp = Eigen::Matrix3d::Zero();
    Hpc[f] = Eigen::MatrixXd::Zero(3, n);
    gp[f].setZero();
    add_floor(o, points[f], pb.params, Hpp, gp[f]);
    for (std::size_t i = 0; i < o.cameras.size(); ++i) {
      Vec2 r;
      Mat23 Jp;
      Mat2C Jc;
      if (!linearise(pb.base, u, o, int(i), points[f], r, Jp, Jc)) continue;
      const double w = huber_weight(r.norm(), pb.params.huber_px);
      const int c0 = kPerCamera * o.cameras[i];
      Hpp += w * Jp.transpose() * Jp;
      Hpc[f].middleCols<kPerCamera>(c0) += w * Jp.transpose() * Jc;
      S.block<kPerCamera, kPerCamera>(c0, c0) += w * Jc.transpose() * Jc;
      b.segment<kPerCamera>(c0) += w * Jc.transpose() * r;
      gp[f] += w * Jp.transpose() * r;
    }
    Hpp +=
        lambda * Eigen::Matrix3d(Hpp.diagonal().asDiagonal()) + 1e-12 * Eigen::Matrix3d::Identity();
    Hpp_inv[f] = Hpp.inverse();
    S -= Hpc[f].transpose() * Hpp_inv[f] * Hpc[f];
    b -= Hpc[f].transpose() * Hpp_inv[f] * gp[f];
  }
  S += lambda * Eigen::MatrixXd(S.diagonal().asDiagonal());
  du = S.ldlt().solve(-b);
  dp.resize(pb.obs.size());
  for (std::size_t f = 0; f < pb.obs.size(); ++f) dp[f] = -Hpp_inv[f] * (gp[f] + Hpc[f] * du);
}

double robust_rms(const Rig& r, const std::vector<RigCorrespondence>& obs,
                  const std::vector<Vec3>& points, double k, int* inliers) {
  double sum = 0;
  int n = 0, in = 0;
  for (std::size_t f = 0; f < obs.size(); ++f)
    for (std::size_t i = 0; i < obs[f].cameras.size(); ++i) {
      const auto px = project(r.cameras[obs[f].cameras[i]], points[f]);
      if (!px) continue;
      const double e = (*px - obs[f].raw_pixels[i]).norm();
      if (e <= 3 * k) {
        sum += e * e;
        ++in;
      }
      ++n;
    }
  if (inliers) *inliers = int(obs.size()) * in / std::max(n, 1);
  return in > 0 ? std::sqrt(sum / in) : 0.0;
}

}  // namespace

RigCamera apply_correction(const RigCamera& camera, const CameraCorrection& c) {
  RigCamera r = camera;
  const double f = camera.model.fx, rc = corner_radius(camera.model);
  r.model.k1 += c.k1_px / (f * rc * rc * rc);
  const double df = c.focal_px / rc;
  r.model.fx += df;
  r.model.fy += df * camera.model.fy / camera.model.fx;
  const Vec3 rot = c.rotation_px / f;
  if (rot.norm() > 0)
    r.T_rig_camera.linear() = camera.T_rig_camera.linear() *
                              Eigen::AngleAxisd(rot.norm(), rot.normalized()).toRotationMatrix();
  return r;
}

RigRefinement refine_rig(const Rig& rig, const std::vector<RigCorrespondence>& obs,
                         const SelfCalibrationParams& params) {
  params.validate();
  if (obs.size() < 20)
    throw InputError("self-calibration", 0, "correspondences",
                     "only " + std::to_string(obs.size()) + " usable matches (need 20 or more)");
  for (const auto& o : obs)
    for (int c : o.cameras)
      if (c < 0 || c >= int(rig.size()))
        throw InputError("self-calibration", 0, "cameras",
                         "correspondence names camera " + std::to_string(c) + " not in the rig");
  Problem pb{rig, obs, params, {}};
  const double k = params.huber_px;
  // Floor points of known height observe the common convergence, pitch and roll, but neither
  // the common yaw (about optical y) nor the common focal change (it scales depths along the
  // optical axes, which leaves heights alone).
  const auto floor_points =
      std::count_if(obs.begin(), obs.end(), [](const RigCorrespondence& o) { return o.on_floor; });
  pb.gauge = floor_points >= 20 && params.floor_sigma_m > 0 ? std::vector<int>{1, 3}
                                                            : std::vector<int>{0, 1, 2, 3};
  Eigen::VectorXd u = Eigen::VectorXd::Zero(kPerCamera * pb.ncam());
  std::vector<Vec3> points(obs.size());
  for (std::size_t f = 0; f < obs.size(); ++f)
    points[f] = triangulate(rig, obs[f], obs[f].p_rig, params);

  RigRefinement out;
  out.rms_before_px = robust_rms(rig, obs, points, k, nullptr);
  double cost = total_cost(pb, u, points), lambda = 1e-3;
  for (int it = 0; it < params.iterations; ++it) {
    Eigen::VectorXd du;
    std::vector<Vec3> dp;
    lm_step(pb, u, points, lambda, du, dp);
    const Eigen::VectorXd u_new = u + du;
    std::vector<Vec3> p_new(points.size());
    for (std::size_t f = 0; f < points.size(); ++f) p_new[f] = points[f] + dp[f];
    const double c_new = total_cost(pb, u_new, p_new);
    if (c_new < cost) {
      const bool converged = cost - c_new < 1e-7 * cost;
      u = u_new, points = std::move(p_new), cost = c_new;
      lambda = std::max(lambda / 10, 1e-9);
      if (converged) break;
    } else {
      lambda *= 10;
      if (lambda > 1e6) break;
    }
  }
  out.rig = corrected(rig, u);
  for (int c = 0; c < pb.ncam(); ++c)
    out.corrections.push_back(to_correction(u.segment<kPerCamera>(kPerCamera * c)));
  out.observations = int(obs.size());
  out.floor_points = int(floor_points);
  out.rms_after_px = robust_rms(out.rig, obs, points, k, &out.inliers);
  return out;
}

}  // namespace evg::mapper
