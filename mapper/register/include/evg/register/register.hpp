#pragma once
// Grid-to-grid registration (docs/registration.md): the occupied cells of a PARTIAL evidence
// grid are scored against a smooth, interpolated occupancy probability of a WORKING grid,
// coarse to fine over a max-pooled pyramid, by Levenberg-Marquardt over a 6-DoF pose with a
// robust loss (the residual of Cartographer's Ceres scan matcher: 1 - P_working(T p)).
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/pose.hpp"

namespace evg::mapper {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

enum class RobustLoss { kHuber, kCauchy };

/// What each sample's residual compares.
enum class Residual {
  /// P_partial(p) - P_working(T p), the partial's probability read at its own sample through
  /// the same pyramid level and interpolation as the working map's: zero at the true pose for
  /// any surface profile (the default).
  kMatchPartial,
  /// 1 - P_working(T p), as Cartographer's Ceres scan matcher: pulls every sample to the
  /// nearest ridge of the smoothed working map, which lies behind a surface seen from one side.
  kOneMinusWorking,
  /// The distance of a point sample to the working points' local plane (PlaneTarget, ICP's
  /// point to plane): for the stereo hits against the working views' hits.
  kPointToPlane,
};

/// How the working map's probability is read between cell centres.
enum class Interpolation {
  kCubicBSpline,  ///< uniform cubic B-spline over 4 x 4 x 4 centres: C2, slightly smoothing
  kCatmullRom,    ///< Catmull-Rom cubic over 4 x 4 x 4 centres: C1, through every centre
  kTrilinear,     ///< over 2 x 2 x 2 centres: cheaper, but kinked at every centre
};

struct RegisterParams {
  // Which cells of the partial map are scored.
  std::size_t samples = 30000;     ///< cells of the partial map scored (the report's 30,000) [1]
  float occupied_log_odds = 0.5f;  ///< a partial cell above this is a candidate [log-odds]
  float empty_log_odds = -0.5f;    ///< a 6-neighbour below this makes it a boundary cell [log-odds]
  int spread_cells = 4;  ///< samples are dealt round-robin over blocks of this edge [cells]

  // The working map's pyramid and the solver.
  int levels = 3;           ///< pyramid levels; level l has cells 2^l times the grid's [1]
  bool blur_coarse = true;  ///< smooth the coarse levels (1-2-1 per axis) after pooling
  /// Each map's log-odds are scaled so that the median of its positive cells reads this before
  /// they become probabilities: a map of one stop and a map of fifty hold the same surfaces at
  /// very different evidence, and unequal amplitudes pull the match residual off the surfaces.
  /// 0: the log-odds as they are [log-odds]
  float normalised_log_odds = 2.0f;
  Interpolation interpolation = Interpolation::kCubicBSpline;
  Residual residual = Residual::kMatchPartial;
  int max_iterations = 25;  ///< Levenberg-Marquardt iterations per level [1]
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 0.3;     ///< residual where the robust loss turns [probability]
  double prior_weight = 0.01;  ///< pull toward the first guess, per sample: translation
                               ///< [1/m^2], rotation [1/(m^2)] at the samples' RMS radius
  /// With a MotionPrior: how far one registration is trusted along the direction its samples
  /// fix best; weaker directions in proportion to their information. Chosen on the development
  /// hallway (seed 1) from 4, 8, 15 and 40 mm (docs/registration.md); point to plane is
  /// trusted further (chosen_registration_sigma) [m]
  double registration_sigma_m = 0.008;
  /// With a MotionPrior (every residual): the samples' best-fixed rotation is trusted to
  /// `registration_sigma_m` at their RMS radius, as their best-fixed translation is trusted to
  /// it (the prior's rotation stiffness is scaled to match). Off: rotations are trusted in
  /// proportion to their information beside the translation's best. Chosen on the development
  /// hallway with seeds 1, 3 and 4 (docs/registration.md, "Rotations trusted at the samples'
  /// radius").
  bool trust_rotations_at_radius = true;
  double translation_eps = 1e-5;  ///< converged when a step moves less than this [m] ...
  double rotation_eps = 1e-5;     ///< ... and turns less than this [rad]

  // Degeneracy.
  double weak_fraction = 0.02;  ///< a direction whose information eigenvalue is below this
                                ///< fraction of the largest is weak (rotations scaled by the
                                ///< samples' RMS radius, so both are in 1/m^2) [1]

  /// Throws evg::InputError naming `where` and the bad key.
  void validate(const std::string& where = "register") const;
};

/// What is known of the first guess before the samples are scored: a Gaussian prior on the pose
/// (e.g. the odometry's error since the last registered stop). With it, the registration is the
/// information-weighted compromise of the samples (trusted to `registration_sigma_m`) and the
/// first guess, solved in one cost, and `prior_weight` is not used.
/// The registration sigma chosen for each residual on the drifting development hallway (seed 1;
/// docs/registration.md): 8 mm for the probability residuals (from 4, 8, 15 and 40 mm), 4 mm
/// point to plane (from 2, 3, 4, 6 and 8 mm), whose distances have no pull along a surface.
[[nodiscard]] double chosen_registration_sigma(Residual residual);

struct MotionPrior {
  /// One standard deviation of the first guess's error per direction: x, y, z of `centre` [m],
  /// roll, pitch, yaw [rad] (working frame); all must be positive.
  Vec6 sigma = Vec6::Zero();
  Vec3 centre = Vec3::Zero();  ///< where the translation is measured, partial frame (the rig) [m]
};

/// A direction the partial map does not fix.
struct WeakDirection {
  Vec6 axis;         ///< unit eigenvector over (x, y, z, roll, pitch, yaw), rotations scaled
  double ratio = 0;  ///< its eigenvalue / the largest eigenvalue [1]
  std::string name;  ///< "x", "yaw", ... when one component holds >= 80% of it, else a mix
};

struct RegisterResult {
  Pose T_working_partial = Pose::Identity();  ///< maps partial-grid world points into the working
  /// J^T W J at the solution on the finest level, over the step (dt [m], dw [rad]) that moves
  /// the partial map in the working frame and turns it about `rotation_centre` [1/m^2, 1/(m rad),
  /// 1/rad^2]. W: the robust loss's weights.
  Mat6 information = Mat6::Zero();
  /// information^-1 times the residual variance (sum of weighted squared residuals over n - 6);
  /// directions with eigenvalue below 1e-12 of the largest are given that floor [m^2, rad^2].
  Mat6 covariance = Mat6::Zero();
  Vec3 rotation_centre = Vec3::Zero();  ///< centroid of the samples, working frame [m]
  Vec6 eigenvalues = Vec6::Zero();      ///< of the scaled information, ascending [1/m^2]
  std::vector<WeakDirection> weak;      ///< empty when every direction is fixed
  bool converged = false;               ///< the finest level's last step was below the eps
  int iterations = 0;                   ///< Levenberg-Marquardt iterations, all levels [1]
  double seconds = 0;       ///< wall time of the optimisation (and sample selection, if done) [s]
  std::size_t samples = 0;  ///< cells scored
  double cost = 0;          ///< robust cost at the solution, finest level, per sample [1]
  double mean_probability = 0;  ///< mean P_working at the samples' solution positions [1]
};

/// The working map, prepared once: per level, the occupancy probability 1 / (1 + e^-sL) at the
/// cell centres (s from `normalised_log_odds`; max-pooled 2x2x2 per level, optionally
/// smoothed), read by `interpolation`. Outside the grid: 0.5.
class RegistrationTarget {
 public:
  RegistrationTarget() = default;
  RegistrationTarget(const DenseGrid<float>& working, const RegisterParams& params);
  RegistrationTarget(RegistrationTarget&&) noexcept = default;
  RegistrationTarget& operator=(RegistrationTarget&&) noexcept = default;

  [[nodiscard]] const GridSpec& spec() const { return spec_; }
  /// The factor the map's log-odds were scaled by (1 when not normalised or nothing is occupied).
  [[nodiscard]] double log_odds_scale() const { return log_odds_scale_; }
  [[nodiscard]] int levels() const { return int(levels_.size()); }
  [[nodiscard]] const DenseGrid<float>& level(int l) const { return levels_[std::size_t(l)]; }
  /// Interpolated probability at a working-frame point on level `l`, and its gradient [1/m].
  [[nodiscard]] double probability(int l, const Vec3& p_working, Vec3* gradient = nullptr) const;

 private:
  double cubic(int l, const Vec3& p_working, Vec3* gradient) const;
  double trilinear(int l, const Vec3& p_working, Vec3* gradient) const;

  GridSpec spec_;
  Interpolation interpolation_ = Interpolation::kCubicBSpline;
  double log_odds_scale_ = 1.0;
  std::vector<DenseGrid<float>> levels_;
};

/// The informative cells of `partial`, as cell centres in its world frame: cells above the
/// occupied threshold, first those with a 6-neighbour below the empty threshold (surfaces seen
/// from free space), dealt round-robin over blocks of `spread_cells` (blocks in a fixed
/// pseudo-random order) so that they spread over the volume; at most `params.samples`.
[[nodiscard]] std::vector<Vec3> select_samples(const DenseGrid<float>& partial,
                                               const RegisterParams& params);

/// The partial map's samples and what each residual aims at.
struct PartialSamples {
  std::vector<Vec3> points;                ///< cell centres, partial frame [m]
  std::vector<std::vector<float>> target;  ///< per pyramid level, per point: P the residual aims at
};

/// select_samples(), then the targets: the partial's own pyramid read at each point
/// (Residual::kMatchPartial) or 1 (kOneMinusWorking).
[[nodiscard]] PartialSamples prepare_samples(const DenseGrid<float>& partial,
                                             const RegisterParams& params);

/// Points of the partial frame as samples (e.g. the stereo hits of a stop, docs/registration.md):
/// at most `params.samples`, dealt round-robin over blocks of `spread_cells`^3 cells of `spec`
/// as select_samples() deals cells; points outside it are dropped. With Residual::kMatchPartial
/// each aims, as prepare_samples() has it, at `own` (the partial's map of these points, e.g. its
/// hit map; required then, throws evg::InputError without it) read through the same pyramid;
/// otherwise at 1 (one-minus: a point should lie on the working map's ridge). Deterministic.
[[nodiscard]] PartialSamples prepare_point_samples(const std::vector<Vec3>& points,
                                                   const GridSpec& spec,
                                                   const RegisterParams& params,
                                                   const DenseGrid<float>* own = nullptr);

/// Registers prepared samples (partial frame) to a prepared working map from `T_init`, with the
/// first guess's stated uncertainty when `prior` is given.
[[nodiscard]] RegisterResult register_samples(const RegistrationTarget& target,
                                              const PartialSamples& samples, const Pose& T_init,
                                              const RegisterParams& params,
                                              const MotionPrior* prior = nullptr);

class PlaneTarget;
/// Point to plane against the working points' local planes (plane_target.hpp), as ICP does it:
/// each sample is matched to the plane of the voxel it falls in (within the gate), one
/// Gauss-Newton step is taken with the matches held, and the samples are matched again; coarse
/// to fine over the planes' levels. `samples.target` is not read. Its basin is about a voxel.
[[nodiscard]] RegisterResult register_samples(const PlaneTarget& planes,
                                              const PartialSamples& samples, const Pose& T_init,
                                              const RegisterParams& params,
                                              const MotionPrior* prior = nullptr);

/// `coarse` (a hit map, residual 1 - P, its whole pyramid) brings the pose into the planes'
/// basin, and the planes then give the pose, its information and covariance (metric: the
/// residual is a distance). Iterations and seconds are the two stages' sums.
[[nodiscard]] RegisterResult register_samples(const RegistrationTarget& coarse,
                                              const PlaneTarget& planes,
                                              const PartialSamples& samples, const Pose& T_init,
                                              const RegisterParams& params,
                                              const MotionPrior* prior = nullptr);

/// Checks the grids agree (cell size and dims; throws evg::InputError naming both names and
/// both values), selects the samples, prepares the working map and registers.
[[nodiscard]] RegisterResult register_grids(const DenseGrid<float>& partial,
                                            const DenseGrid<float>& working, const Pose& T_init,
                                            const RegisterParams& params,
                                            const std::string& partial_name = "partial",
                                            const std::string& working_name = "working");

/// Throws evg::InputError when the grids' cell sizes or dims differ, naming both.
void check_same_grid(const GridSpec& partial, const GridSpec& working,
                     const std::string& partial_name, const std::string& working_name);

/// Largest |A p - B p| over the points [m] (0 for none): the worst-case cell displacement.
[[nodiscard]] double worst_displacement(const Pose& A, const Pose& B,
                                        const std::vector<Vec3>& points);

/// Centres of the cells of `grid` above `occupied_log_odds` within `radius_m` of `centre`.
[[nodiscard]] std::vector<Vec3> occupied_cells_within(const DenseGrid<float>& grid,
                                                      const Vec3& centre, double radius_m,
                                                      float occupied_log_odds = 0.5f);

/// Names the six pose directions: x, y, z, roll, pitch, yaw.
[[nodiscard]] const char* direction_name(int k);

/// The median log-odds of the cells with positive log-odds (0 when there are none): a measure
/// of a map's evidence that scales with it.
[[nodiscard]] float median_positive_log_odds(const DenseGrid<float>& grid);

}  // namespace evg::mapper
