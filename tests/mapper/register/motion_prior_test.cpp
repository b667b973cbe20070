// A motion prior weighs the first guess's stated error against the samples (the known-answer
// test's corner room, where every direction is fixed): a vague one leaves the registration as
// it was, a tight one holds the first guess, and its translation is measured at its own centre
// (the rig), not at the samples' centroid.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "evg/core/error.hpp"
#include "evg/register/register.hpp"
#include "evg/testing/evidence_grid_synthetic.hpp"
#include "evg/testing/yaw_share.hpp"

namespace {

using evg::Pose;
using evg::Vec3;
using evg::mapper::MotionPrior;
using evg::mapper::RegisterParams;
using evg::mapper::RegisterResult;

constexpr double kDeg = M_PI / 180.0;

struct Pair {
  evg::DenseGrid<float> partial, working;
  std::vector<Vec3> cells;  // the partial's occupied cells near the rig, for the verdict
};

const Vec3 kSeen(1.25, 1.25, 0.3);

Pair the_pair(const Pose& truth) {
  Pair p;
  p.partial = evg::test::evidence_grid(evg::test::small_room_spec(), evg::test::corner_room(),
                                       Pose::Identity(), kSeen, 1.1);
  p.working =
      evg::test::evidence_grid(evg::test::small_room_spec(), evg::test::corner_room(), truth);
  p.cells = evg::mapper::occupied_cells_within(p.partial, kSeen, 5.0);
  return p;
}

Pose rotated_about(const Vec3& c, double angle, const Vec3& axis) {
  Pose R = Pose::Identity();
  R.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return Eigen::Translation3d(c) * R * Eigen::Translation3d(-c);
}

RegisterResult register_pair(const Pair& p, const Pose& first_guess, const MotionPrior* prior) {
  const RegisterParams params;
  const auto samples = evg::mapper::prepare_samples(p.partial, params);
  const evg::mapper::RegistrationTarget target(p.working, params);
  return evg::mapper::register_samples(target, samples, first_guess, params, prior);
}

MotionPrior prior_of(double sigma_m, double sigma_rad, const Vec3& centre = kSeen) {
  MotionPrior m;
  m.sigma << sigma_m, sigma_m, sigma_m, sigma_rad, sigma_rad, sigma_rad;
  m.centre = centre;
  return m;
}

const Pose kTruth = evg::make_pose(Vec3(0.004, -0.003, 0.002), 0.5 * kDeg);
const Pose kGuess = evg::make_pose(Vec3(0.034, -0.028, 0.012), 2.5 * kDeg);

TEST(MotionPrior, AVagueOneLeavesTheRegistrationAtTheTruth) {
  const Pair p = the_pair(kTruth);
  const MotionPrior vague = prior_of(10.0, 3.0);
  const RegisterResult r = register_pair(p, kGuess, &vague);
  EXPECT_GT(evg::mapper::worst_displacement(kGuess, kTruth, p.cells), 0.04);
  EXPECT_LT(evg::mapper::worst_displacement(r.T_working_partial, kTruth, p.cells), 0.002);
}

TEST(MotionPrior, ATightOneHoldsTheFirstGuess) {
  const Pair p = the_pair(kTruth);
  const MotionPrior tight = prior_of(1e-5, 1e-5);
  const RegisterResult r = register_pair(p, kGuess, &tight);
  EXPECT_LT(evg::mapper::worst_displacement(r.T_working_partial, kGuess, p.cells), 5e-4);
}

TEST(MotionPrior, TheResultIsTheInformationWeightedCompromise) {
  // The guess is the truth moved 2 cm along y; the prior pins every other direction. Along y
  // the samples hold information alpha H_yy, alpha = 1 / (registration_sigma^2 lambda_max),
  // lambda_max the largest of the samples' translation information (here z: the floor), and
  // the prior 1 / sigma_y^2: the result lies the prior's share of the way from the truth.
  const Pair p = the_pair(kTruth);
  const double shift = 0.02, sigma_y = 0.025, sigma_reg = RegisterParams{}.registration_sigma_m;
  const Pose guess = Eigen::Translation3d(Vec3(0, shift, 0)) * kTruth;
  MotionPrior m = prior_of(1e-5, 1e-5);
  m.sigma[1] = sigma_y;
  const RegisterResult r = register_pair(p, guess, &m);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(r.information.topLeftCorner<3, 3>());
  const double data_y = r.information(1, 1) / (sigma_reg * sigma_reg * es.eigenvalues()[2]);
  const double prior_y = 1 / (sigma_y * sigma_y);
  const double share = prior_y / (prior_y + data_y);
  ASSERT_GT(share, 0.2);  // both are felt
  ASSERT_LT(share, 0.8);
  const double off = (r.T_working_partial * m.centre - kTruth * m.centre).y();
  EXPECT_NEAR(off / shift, share, 0.1)
      << "information along y: samples " << data_y << ", prior " << prior_y;
}

TEST(MotionPrior, ItsTranslationIsMeasuredAtItsCentre) {
  // The guess is the truth turned 2 degrees about a point a metre from the samples. A prior
  // that pins that point's position (rotation vague) is met by the truth exactly, so the
  // registration must still reach it; measured at the samples' centroid it would not be.
  const Pair p = the_pair(kTruth);
  const Vec3 centre_partial(0.2, 2.2, 0.3);
  const Pose guess = rotated_about(kTruth * centre_partial, 2 * kDeg, Vec3(0.1, 0.2, 1)) * kTruth;
  MotionPrior m = prior_of(1e-5, 3.0, centre_partial);
  const RegisterResult r = register_pair(p, guess, &m);
  EXPECT_GT(evg::mapper::worst_displacement(guess, kTruth, p.cells), 0.03);
  EXPECT_LT(evg::mapper::worst_displacement(r.T_working_partial, kTruth, p.cells), 0.002);
}

TEST(MotionPrior, TheBestFixedRotationIsTrustedAtTheSamplesRadius) {
  // The guess is the truth turned 1 degree in yaw about the samples' centroid; the prior pins
  // every other direction there. The result keeps the prior's share of the turn, the samples'
  // yaw information scaled so that their best-fixed rotation is trusted to registration_sigma
  // at their RMS radius, or, the former way, by the scale of their best-fixed translation.
  const Pair p = the_pair(kTruth);
  RegisterParams params;
  const auto samples = evg::mapper::prepare_samples(p.partial, params);
  const evg::mapper::RegistrationTarget target(p.working, params);
  const evg::test::Spread spread = evg::test::centroid_and_rms_radius(samples.points);
  const Vec3 c = spread.centroid;
  const double turn = 1 * kDeg, sigma_yaw = 3 * kDeg;
  const Pose guess = rotated_about(kTruth * c, turn, Vec3::UnitZ()) * kTruth;
  MotionPrior m = prior_of(1e-5, 1e-5, c);
  m.sigma[5] = sigma_yaw;
  double kept[2] = {0, 0};
  for (int at_radius : {0, 1}) {
    params.trust_rotations_at_radius = at_radius == 1;
    const RegisterResult r = evg::mapper::register_samples(target, samples, guess, params, &m);
    kept[at_radius] = evg::test::yaw_left(r.T_working_partial, kTruth, turn);
    const double expected = evg::test::expected_yaw_kept(r.information, params.registration_sigma_m,
                                                         sigma_yaw, spread.radius, at_radius == 1);
    // Measured: 0.241 of the turn kept against 0.241 expected by information, 0.111 against
    // 0.127 at the radius.
    EXPECT_NEAR(kept[at_radius] / expected, 1.0, 0.2)
        << "kept " << kept[at_radius] << ", expected " << expected << ", at radius " << at_radius;
  }
  EXPECT_LT(kept[1], 0.7 * kept[0])
      << "kept " << kept[0] << " by information, " << kept[1] << " at the radius";
}

TEST(MotionPrior, ASigmaThatIsNotPositiveIsRefused) {
  const Pair p = the_pair(kTruth);
  MotionPrior m = prior_of(0.01, 0.01);
  m.sigma[4] = 0;
  EXPECT_THROW((void)register_pair(p, kGuess, &m), evg::InputError);
}

}  // namespace
