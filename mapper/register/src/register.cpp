// Levenberg-Marquardt over a 6-DoF pose, coarse to fine: residual 1 - P_working(T p) per
// sample, robust loss, the step (dt, dw) applied on the left about the samples' centroid.
#include "evg/register/register.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include "evg/core/error.hpp"
#include "evg/register/plane_target.hpp"

namespace evg::mapper {
namespace {

struct Linearization {
  Mat6 H = Mat6::Zero();   // sum w J^T J
  Vec6 g = Vec6::Zero();   // sum w J^T r
  double cost = 0;         // sum rho(r)
  double weighted_sq = 0;  // sum w r^2
  double probability = 0;  // sum P

  Linearization& operator+=(const Linearization& o) {
    H += o.H;
    g += o.g;
    cost += o.cost;
    weighted_sq += o.weighted_sq;
    probability += o.probability;
    return *this;
  }
};

double robust_rho(double r, const RegisterParams& p) {
  const double s = p.loss_scale, a = std::abs(r);
  if (p.loss == RobustLoss::kHuber) return a <= s ? 0.5 * r * r : s * (a - 0.5 * s);
  return 0.5 * s * s * std::log1p((r * r) / (s * s));
}

double robust_weight(double r, const RegisterParams& p) {
  const double s = p.loss_scale, a = std::abs(r);
  if (p.loss == RobustLoss::kHuber) return a <= s ? 1.0 : s / a;
  return 1.0 / (1.0 + (r * r) / (s * s));
}

// Cost (and, with `jacobian`, the normal equations) of the samples at pose T on `level`; the
// rotation part of the step turns about `centre` (working frame).
Linearization linearize(const RegistrationTarget& target, int level, const PartialSamples& s,
                        const Pose& T, const Vec3& centre, const RegisterParams& params,
                        bool jacobian) {
  const Mat3 R = T.linear();
  const Vec3 t = T.translation();
  const std::vector<Vec3>& p = s.points;
  const std::vector<float>& aim = s.target[std::size_t(level)];
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, p.size(), 1024), Linearization{},
      [&](const tbb::blocked_range<std::size_t>& r, Linearization acc) {
        Vec3 grad;
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const Vec3 q = R * p[i] + t;
          const double prob = target.probability(level, q, jacobian ? &grad : nullptr);
          const double res = aim[i] - prob;
          acc.cost += robust_rho(res, params);
          acc.probability += prob;
          if (!jacobian) continue;
          const double w = robust_weight(res, params);
          Vec6 J;
          J.head<3>() = -grad;
          J.tail<3>() = -(q - centre).cross(grad);
          acc.H.selfadjointView<Eigen::Upper>().rankUpdate(J, w);
          acc.g += w * res * J;
          acc.weighted_sq += w * res * res;
        }
        return acc;
      },
      [](Linearization a, const Linearization& b) { return a += b; });
}

Mat6 full(const Mat6& upper) {
  Mat6 m = upper.selfadjointView<Eigen::Upper>();
  return m;
}

// The step (dt, dw) about `centre`, applied on the left: q' = Exp(dw) (q - c) + c + dt.
Pose apply_step(const Pose& T, const Vec6& d, const Vec3& centre) {
  Pose D = Pose::Identity();
  const Vec3 w = d.tail<3>();
  const double angle = w.norm();
  if (angle > 0) D.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  D.translation() = centre + d.head<3>() - D.linear() * centre;
  Pose out = D * T;
  // Keep the rotation orthonormal over many steps.
  out.linear() = Eigen::Quaterniond(out.linear()).normalized().toRotationMatrix();
  return out;
}

std::string weak_name(const Vec6& v) {
  int best = 0;
  v.cwiseAbs().maxCoeff(&best);
  if (v[best] * v[best] >= 0.8) return direction_name(best);
  std::string s;
  char buf[48];
  for (int k = 0; k < 6; ++k)
    if (v[k] * v[k] >= 0.1) {
      std::snprintf(buf, sizeof buf, "%s%s %.2f", s.empty() ? "" : " + ", direction_name(k),
                    v[k] * v[k]);
      s += buf;
    }
  return s;
}

// Eigen-analysis of the information with rotations scaled by the samples' RMS radius.
void analyse(RegisterResult& out, const Linearization& lin, double radius, std::size_t n,
             const RegisterParams& params) {
  out.information = full(lin.H);
  Vec6 scale;
  scale << 1, 1, 1, 1 / radius, 1 / radius, 1 / radius;
  const Mat6 scaled = scale.asDiagonal() * out.information * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Mat6> es(scaled);
  out.eigenvalues = es.eigenvalues();
  const double largest = std::max(out.eigenvalues[5], 0.0);
  for (int k = 0; k < 6; ++k) {
    const double ratio = largest > 0 ? out.eigenvalues[k] / largest : 0.0;
    if (ratio >= params.weak_fraction) continue;
    Vec6 axis = es.eigenvectors().col(k);
    if (axis[0] + axis[1] + axis[2] + axis[3] + axis[4] + axis[5] < 0) axis = -axis;
    out.weak.push_back({axis, ratio, weak_name(axis)});
  }
  // Covariance: the inverse on the unscaled information, tiny eigenvalues floored.
  const Eigen::SelfAdjointEigenSolver<Mat6> eu(out.information);
  const double top = std::max(eu.eigenvalues()[5], 1e-300);
  Vec6 inv;
  for (int k = 0; k < 6; ++k) inv[k] = 1.0 / std::max(eu.eigenvalues()[k], 1e-12 * top);
  const double dof = n > 6 ? double(n - 6) : 1.0;
  out.covariance = (lin.weighted_sq / dof) * eu.eigenvectors() * inv.asDiagonal() *
                   eu.eigenvectors().transpose();
}

// The pull toward the first guess, 0.5 dev^T K dev: the displacement of `point` (partial frame)
// and the rotation vector from T_init to T, in the working frame.
struct PriorTerm {
  Pose T_init = Pose::Identity();
  Vec3 point = Vec3::Zero();
  Vec6 stiffness = Vec6::Zero();

  [[nodiscard]] Vec6 deviation(const Pose& T) const {
    Vec6 dev;
    dev.head<3>() = T * point - T_init * point;
    const Eigen::AngleAxisd aa(T.linear() * T_init.linear().transpose());
    dev.tail<3>() = aa.axis() * aa.angle();
    return dev;
  }
  [[nodiscard]] double cost(const Pose& T) const {
    const Vec6 dev = deviation(T);
    return 0.5 * dev.dot(stiffness.asDiagonal() * dev);
  }
  // Gauss-Newton terms for a step (dt, dw) that turns about T * point: the point moves by dt
  // and the rotation vector by dw (to first order), so the Jacobian is the identity.
  void add(const Pose& T, Mat6& H, Vec6& g) const {
    H += Mat6(stiffness.asDiagonal());
    g += stiffness.asDiagonal() * deviation(T);
  }
};

// Without a MotionPrior, a weak pull (`prior_weight` per sample, about the samples' centroid)
// keeps directions the samples do not fix where they were; the same stiffness on translation
// and on rotation at the RMS radius. With one, its inverse variances.
PriorTerm make_prior(const Pose& T_init, const Vec3& centroid, double radius, std::size_t n,
                     const RegisterParams& params, const MotionPrior* prior) {
  PriorTerm p;
  p.T_init = T_init;
  if (prior) {
    p.point = prior->centre;
    p.stiffness = prior->sigma.cwiseProduct(prior->sigma).cwiseInverse();
    return p;
  }
  const double k_t = params.prior_weight * double(n);
  p.point = centroid;
  p.stiffness << k_t, k_t, k_t, k_t * radius * radius, k_t * radius * radius, k_t * radius * radius;
  return p;
}

// The samples' centroid and RMS radius about it (at least 1 mm): where steps turn, and the
// lever that puts rotations and translations on one scale.
std::pair<Vec3, double> centroid_and_radius(const std::vector<Vec3>& points) {
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : points) centroid += p;
  centroid /= double(points.size());
  double radius_sq = 0;
  for (const Vec3& p : points) radius_sq += (p - centroid).squaredNorm();
  return {centroid, std::max(std::sqrt(radius_sq / double(points.size())), 1e-3)};
}

// The factor that turns the samples' cost into a negative log-likelihood beside a MotionPrior:
// the direction of translation they fix best gets the information 1 / registration_sigma^2.
double data_scale(const Linearization& lin, const RegisterParams& params) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(full(lin.H).topLeftCorner<3, 3>());
  const double top = es.eigenvalues()[2];
  if (!(top > 0)) return 0.0;  // the samples see nothing: the prior alone
  return 1.0 / (params.registration_sigma_m * params.registration_sigma_m * top);
}

// With a MotionPrior and trust_rotations_at_radius: the prior to weigh the samples' cost
// (times `alpha`, data_scale) against, so that their best-fixed rotation is trusted to
// registration_sigma at `radius` as their best-fixed translation is to registration_sigma. The
// cost alpha * samples + prior_t + kappa * prior_r is the same problem as the samples' rotations
// trusted 1 / kappa times more. Otherwise (the weak pull included) `prior` as it is.
PriorTerm prior_for_samples(const PriorTerm& prior, const Linearization& lin, double alpha,
                            double radius, const RegisterParams& params,
                            const MotionPrior* motion) {
  if (!motion || !params.trust_rotations_at_radius) return prior;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(full(lin.H).bottomRightCorner<3, 3>());
  const double top = es.eigenvalues()[2];
  if (!(alpha > 0 && top > 0)) return prior;
  const double sigma_rad = params.registration_sigma_m / radius;
  const double alpha_rotation = 1.0 / (sigma_rad * sigma_rad * top);
  PriorTerm out = prior;
  out.stiffness.tail<3>() *= alpha / alpha_rotation;
  return out;
}

}  // namespace

void RegisterParams::validate(const std::string& where) const {
  auto bad = [&](const char* key, const std::string& why) { throw InputError(where, 0, key, why); };
  if (samples == 0) bad("samples", "must be positive");
  if (!(occupied_log_odds > empty_log_odds))
    bad("occupied_log_odds", "must be above empty_log_odds");
  if (spread_cells < 1) bad("spread_cells", "must be at least 1");
  if (levels < 1 || levels > 8) bad("levels", "must be 1 to 8");
  if (max_iterations < 1) bad("max_iterations", "must be positive");
  if (!(loss_scale > 0)) bad("loss_scale", "must be positive");
  if (!(translation_eps > 0)) bad("translation_eps", "must be positive");
  if (!(rotation_eps > 0)) bad("rotation_eps", "must be positive");
  if (!(weak_fraction > 0 && weak_fraction < 1)) bad("weak_fraction", "must be in (0, 1)");
  if (!(prior_weight >= 0)) bad("prior_weight", "must not be negative");
  if (!(registration_sigma_m > 0 && registration_sigma_m < 10))
    bad("registration_sigma_m", "must be in (0, 10) m");
  if (!(normalised_log_odds >= 0 && normalised_log_odds < 50))
    bad("normalised_log_odds", "must be 0 (off) or in (0, 50) log-odds");
}

double chosen_registration_sigma(Residual residual) {
  return residual == Residual::kPointToPlane ? 0.004 : RegisterParams{}.registration_sigma_m;
}

const char* direction_name(int k) {
  static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  return names[std::clamp(k, 0, 5)];
}

RegisterResult register_samples(const RegistrationTarget& target, const PartialSamples& samples,
                                const Pose& T_init, const RegisterParams& params,
                                const MotionPrior* prior) {
  params.validate();
  if (prior && !(prior->sigma.minCoeff() > 0 && prior->sigma.allFinite()))
    throw InputError("register", 0, "prior.sigma", "every standard deviation must be positive");
  const std::vector<Vec3>& p_partial = samples.points;
  if (samples.target.size() < std::size_t(std::min(params.levels, target.levels())))
    throw InputError("register", 0, "levels", "the samples were prepared for fewer levels");
  const auto start = std::chrono::steady_clock::now();
  RegisterResult out;
  out.T_working_partial = T_init;
  out.samples = p_partial.size();
  if (p_partial.size() < 6 || target.levels() == 0)
    throw InputError("register", 0, "samples",
                     "the partial map has " + std::to_string(p_partial.size()) +
                         " occupied cells; at least 6 are needed");
  const std::pair<Vec3, double> spread = centroid_and_radius(p_partial);
  const Vec3 centroid = spread.first;
  const double radius = spread.second;

  const PriorTerm prior_term =
      make_prior(T_init, centroid, radius, p_partial.size(), params, prior);
  // Steps turn about the prior's point: there its stiffness is diagonal in the step, so that
  // Levenberg-Marquardt's diagonal damping does not lock a rotation the prior leaves free.
  const Vec3 pivot = prior_term.point;
  Pose T = T_init;
  Linearization lin;
  const int coarsest = std::min(params.levels, target.levels()) - 1;
  for (int level = coarsest; level >= 0; --level) {
    double mu = 1e-4;
    Vec3 centre = T * pivot;
    lin = linearize(target, level, samples, T, centre, params, true);
    const double alpha = prior ? data_scale(lin, params) : 1.0;
    const PriorTerm level_prior = prior_for_samples(prior_term, lin, alpha, radius, params, prior);
    bool level_converged = false;
    for (int it = 0; it < params.max_iterations; ++it) {
      ++out.iterations;
      Mat6 H = alpha * full(lin.H);
      Vec6 g = alpha * lin.g;
      level_prior.add(T, H, g);
      const double top = std::max(H.diagonal().maxCoeff(), 1e-12);
      Mat6 A = H;
      for (int k = 0; k < 6; ++k) A(k, k) += mu * std::max(H(k, k), 1e-6 * top);
      const Vec6 d = -A.ldlt().solve(g);
      const Pose T_new = apply_step(T, d, centre);
      // The trial is linearized whole: most steps are taken, and then it is the next `lin`
      // (the cost is the same sum, with or without the Jacobian).
      Linearization trial = linearize(target, level, samples, T_new, T_new * pivot, params, true);
      const double cost_new = alpha * trial.cost + level_prior.cost(T_new);
      const double cost_now = alpha * lin.cost + level_prior.cost(T);
      // Coarse levels only need to bring the pose into the next level's basin.
      const double loose = level > 0 ? 0.05 * target.level(level).spec().cell_size : 0.0;
      const bool small =
          d.head<3>().norm() < std::max(params.translation_eps, loose) &&
          d.tail<3>().norm() * radius < std::max(params.rotation_eps * radius, loose);
      if (cost_new < cost_now) {
        T = T_new;
        mu = std::max(mu / 3, 1e-9);
        centre = T * pivot;
        lin = trial;
        if (small) {
          level_converged = true;
          break;
        }
      } else {
        mu *= 5;
        if (small || mu > 1e6) {  // no smaller step lowers the cost: a minimum
          level_converged = true;
          break;
        }
      }
    }
    if (level == 0) out.converged = level_converged;
  }
  out.T_working_partial = T;
  out.rotation_centre = T * centroid;
  if (pivot != centroid)  // the information is reported about the samples' centroid
    lin = linearize(target, 0, samples, T, out.rotation_centre, params, true);
  out.cost = lin.cost / double(p_partial.size());
  out.mean_probability = lin.probability / double(p_partial.size());
  analyse(out, lin, radius, p_partial.size(), params);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

namespace {

// The samples matched to their planes at pose T on `level` (each to the plane of the voxel it
// falls in, if within the gate), linearized with those matches held: residual n . (q - c).
Linearization linearize_planes(const PlaneTarget& planes, int level, const PartialSamples& s,
                               const Pose& T, const Vec3& centre, const RegisterParams& params,
                               std::size_t* matched) {
  RegisterParams loss = params;
  loss.loss = RobustLoss::kHuber;
  loss.loss_scale = planes.loss_scale(level);
  const double gate = planes.gate(level);
  const Mat3 R = T.linear();
  const Vec3 t = T.translation();
  struct Acc {
    Linearization lin;
    std::size_t matched = 0;
  };
  const Acc acc = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, s.points.size(), 1024), Acc{},
      [&](const tbb::blocked_range<std::size_t>& r, Acc a) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const Vec3 q = R * s.points[i] + t;
          const LocalPlane* plane = planes.plane_at(level, q);
          if (!plane) continue;
          const double res = plane->normal.dot(q - plane->point);
          if (std::abs(res) > gate) continue;
          const double w = robust_weight(res, loss);
          Vec6 J;
          J.head<3>() = plane->normal;
          J.tail<3>() = (q - centre).cross(plane->normal);
          a.lin.H.selfadjointView<Eigen::Upper>().rankUpdate(J, w);
          a.lin.g += w * res * J;
          a.lin.cost += robust_rho(res, loss);
          a.lin.weighted_sq += w * res * res;
          a.lin.probability += 1;  // the share of samples matched to a plane
          ++a.matched;
        }
        return a;
      },
      [](Acc a, const Acc& b) {
        a.lin += b.lin;
        a.matched += b.matched;
        return a;
      });
  *matched = acc.matched;
  return acc.lin;
}

// Point to plane, as ICP does it: match every sample to a plane, take one Gauss-Newton step
// with the matches held, match again. Held matches give no reward for moving samples into
// where more planes are, and a plane none for sliding along it.
RegisterResult solve_planes(const PlaneTarget& planes, const PartialSamples& samples,
                            const Pose& T_init, const Pose& from, const RegisterParams& params,
                            const MotionPrior* prior) {
  params.validate();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Vec3>& p = samples.points;
  if (p.size() < 6)
    throw InputError(
        "register", 0, "samples",
        "the partial map has " + std::to_string(p.size()) + " samples; at least 6 are needed");
  const std::pair<Vec3, double> spread = centroid_and_radius(p);
  const Vec3 centroid = spread.first;
  const double radius = spread.second;
  // The weak pull of prior_weight is meant beside probability residuals (about 1 / cell per
  // metre); a distance residual's information is some 1e5 times smaller, so is the pull.
  RegisterParams weak = params;
  weak.prior_weight = params.prior_weight * planes.voxel_size(0) * planes.voxel_size(0);
  const PriorTerm prior_term = make_prior(T_init, centroid, radius, p.size(), weak, prior);
  const Vec3 pivot = prior_term.point;
  RegisterResult out;
  out.samples = p.size();
  Pose T = from;
  Linearization lin;
  std::size_t matched = 0;
  for (int level = std::min(params.levels, planes.levels()) - 1; level >= 0; --level) {
    bool level_converged = false;
    for (int it = 0; it < params.max_iterations; ++it) {
      ++out.iterations;
      const Vec3 centre = T * pivot;
      lin = linearize_planes(planes, level, samples, T, centre, params, &matched);
      if (matched < 6) break;
      const double alpha = prior ? data_scale(lin, params) : 1.0;
      Mat6 H = alpha * full(lin.H);
      Vec6 g = alpha * lin.g;
      prior_for_samples(prior_term, lin, alpha, radius, params, prior).add(T, H, g);
      const double top = std::max(H.diagonal().maxCoeff(), 1e-12);
      for (int k = 0; k < 6; ++k) H(k, k) += 1e-9 * top;
      const Vec6 d = -H.ldlt().solve(g);
      T = apply_step(T, d, centre);
      const double loose = level > 0 ? 0.05 * planes.voxel_size(level) : 0.0;
      if (d.head<3>().norm() < std::max(params.translation_eps, loose) &&
          d.tail<3>().norm() * radius < std::max(params.rotation_eps * radius, loose)) {
        level_converged = true;
        break;
      }
    }
    if (level == 0) out.converged = level_converged;
  }
  out.T_working_partial = T;
  out.rotation_centre = T * centroid;
  lin = linearize_planes(planes, 0, samples, T, out.rotation_centre, params, &matched);
  out.cost = lin.cost / double(p.size());
  out.mean_probability = lin.probability / double(p.size());
  analyse(out, lin, radius, std::max<std::size_t>(matched, 7), params);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

RegisterResult register_samples(const PlaneTarget& planes, const PartialSamples& samples,
                                const Pose& T_init, const RegisterParams& params,
                                const MotionPrior* prior) {
  return solve_planes(planes, samples, T_init, T_init, params, prior);
}

RegisterResult register_samples(const RegistrationTarget& coarse, const PlaneTarget& planes,
                                const PartialSamples& samples, const Pose& T_init,
                                const RegisterParams& params, const MotionPrior* prior) {
  const RegisterResult a = register_samples(coarse, samples, T_init, params, prior);
  // The planes start where the hit map ended; a stated prior still counts from the first guess.
  RegisterResult b = solve_planes(planes, samples, prior ? T_init : a.T_working_partial,
                                  a.T_working_partial, params, prior);
  b.iterations += a.iterations;
  b.seconds += a.seconds;
  return b;
}

void check_same_grid(const GridSpec& partial, const GridSpec& working,
                     const std::string& partial_name, const std::string& working_name) {
  char buf[256];
  if (partial.cell_size != working.cell_size) {
    std::snprintf(buf, sizeof buf, "cell size %g m differs from %s's %g m", partial.cell_size,
                  working_name.c_str(), working.cell_size);
    throw InputError(partial_name, 0, "cell_size", buf);
  }
  if (partial.dims != working.dims) {
    std::snprintf(buf, sizeof buf, "dims %dx%dx%d differ from %s's %dx%dx%d", partial.dims.x(),
                  partial.dims.y(), partial.dims.z(), working_name.c_str(), working.dims.x(),
                  working.dims.y(), working.dims.z());
    throw InputError(partial_name, 0, "dims", buf);
  }
}

RegisterResult register_grids(const DenseGrid<float>& partial, const DenseGrid<float>& working,
                              const Pose& T_init, const RegisterParams& params,
                              const std::string& partial_name, const std::string& working_name) {
  params.validate();
  check_same_grid(partial.spec(), working.spec(), partial_name, working_name);
  const auto start = std::chrono::steady_clock::now();
  const PartialSamples samples = prepare_samples(partial, params);
  const RegistrationTarget target(working, params);
  RegisterResult out = register_samples(target, samples, T_init, params);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

double worst_displacement(const Pose& A, const Pose& B, const std::vector<Vec3>& points) {
  double worst = 0;
  for (const Vec3& p : points) worst = std::max(worst, (A * p - B * p).norm());
  return worst;
}

std::vector<Vec3> occupied_cells_within(const DenseGrid<float>& grid, const Vec3& centre,
                                        double radius_m, float occupied_log_odds) {
  std::vector<Vec3> out;
  const GridSpec& s = grid.spec();
  for (std::size_t n = 0; n < grid.size(); ++n) {
    if (!(grid[n] > occupied_log_odds)) continue;
    const Vec3 c = s.centre(s.cell_of_linear(n));
    if ((c - centre).norm() <= radius_m) out.push_back(c);
  }
  return out;
}

}  // namespace evg::mapper
