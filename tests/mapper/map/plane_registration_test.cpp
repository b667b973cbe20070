// Point to plane on the stereo hits: the local planes of a point cloud, known answers for the
// registration, and a corridor whose axis the planes report weak.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "evg/map/stereo_hits.hpp"
#include "evg/register/plane_target.hpp"
#include "evg/register/register.hpp"
#include "evg/testing/evidence_grid_synthetic.hpp"
#include "evg/testing/yaw_share.hpp"

namespace evg::mapper {
namespace {

constexpr double kDeg = M_PI / 180.0;

GridSpec room() { return test::small_room_spec(); }

TEST(PlaneTarget, AFlatFaceGivesItsNormalAndAnEdgeNoPlane) {
  GridSpec s = room();
  std::vector<Vec3> pts;
  // A floor at z = 0.1 over x, y in [0.2, 0.6], and a wall x = 1.0 meeting a floor z = 0.08
  // inside one 8 cm voxel (x, y 0.96-1.04, z 0.04-0.12).
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) pts.push_back(Vec3(0.2 + 0.01 * i, 0.2 + 0.01 * j, 0.1));
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      pts.push_back(Vec3(0.97 + 0.004 * i, 0.97 + 0.008 * j, 0.08));  // floor part
      pts.push_back(Vec3(1.0, 0.97 + 0.008 * j, 0.08 + 0.004 * i));   // wall part
    }
  pts.push_back(Vec3(1.9, 1.9, 0.3));  // a lone point: too few for a plane
  PlaneTargetParams p;
  p.voxel_cells = 4;  // 8 cm voxels
  const PlaneTarget t(pts, s, 2, p);
  const LocalPlane* floor = t.plane_at(0, Vec3(0.41, 0.41, 0.1));
  ASSERT_NE(floor, nullptr);
  EXPECT_NEAR(std::abs(floor->normal.z()), 1.0, 1e-9);
  EXPECT_NEAR(floor->point.z(), 0.1, 1e-9);
  EXPECT_EQ(t.plane_at(0, Vec3(0.99, 0.99, 0.09)), nullptr);  // the edge's voxel
  EXPECT_EQ(t.plane_at(0, Vec3(1.9, 1.9, 0.3)), nullptr);
  EXPECT_EQ(t.plane_at(0, Vec3(-1, 0, 0)), nullptr);  // outside the grid
  EXPECT_DOUBLE_EQ(t.voxel_size(1), 2 * t.voxel_size(0));
}

TEST(PlaneRegistration, FromTwoCentimetresAndOneDegreeOffItEndsOnTheMove) {
  const Pose move = test::corner_room_move();
  Pose off = Pose::Identity();
  off.linear() = Eigen::AngleAxisd(1 * kDeg, Vec3(0.3, -0.4, 1).normalized()).toRotationMatrix();
  off.translation() = Vec3(0.012, -0.01, 0.008);
  RegisterParams params;
  params.residual = Residual::kPointToPlane;
  for (double noise : {0.0, 0.005}) {
    const std::vector<Vec3> partial =
        test::surface_points(test::corner_room(), room(), Pose::Identity(), noise, 1, 3000);
    const PlaneTarget planes(
        test::surface_points(test::corner_room(), room(), move, noise, 2, 12000), room(), 3);
    const PartialSamples samples = prepare_point_samples(partial, room(), params);
    const Pose init = off * move;
    ASSERT_GT(worst_displacement(init, move, partial), 0.03);
    const RegisterResult r = register_samples(planes, samples, init, params);
    // Measured: 0.3 mm exact, 1.5 mm with 5 mm of noise on every hit.
    EXPECT_LT(worst_displacement(r.T_working_partial, move, partial), noise > 0 ? 0.002 : 0.0005)
        << "noise " << noise;
    EXPECT_TRUE(r.converged);
    EXPECT_TRUE(r.weak.empty());
  }
}

TEST(PlaneRegistration, AfterTheHitMapAFiveCentimetreThreeDegreeMoveEndsWithinTwoMillimetres) {
  const Pose move = test::corner_room_move();
  RegisterParams params;
  params.residual = Residual::kPointToPlane;
  const std::vector<Vec3> partial =
      test::surface_points(test::corner_room(), room(), Pose::Identity(), 0.005, 1, 3000);
  const std::vector<Vec3> working =
      test::surface_points(test::corner_room(), room(), move, 0.005, 2, 12000);
  const PartialSamples samples = prepare_point_samples(partial, room(), params);
  const RegistrationTarget coarse(hit_map(room(), working), params);
  const RegisterResult r =
      register_samples(coarse, PlaneTarget(working, room(), 3), samples, Pose::Identity(), params);
  EXPECT_GT(worst_displacement(Pose::Identity(), move, partial), 0.08);
  // The hit map alone ends 6.3 mm off (stereo_hits_test.cpp); with the planes, 1.5 mm.
  EXPECT_LT(worst_displacement(r.T_working_partial, move, partial), 0.002);
}

TEST(PlaneRegistration, ACorridorOfTwoWallsAndAFloorReportsItsAxisWeak) {
  const GridSpec s{{256, 128, 64}, 0.02, {0, 0, -0.04}};
  const std::vector<test::Box> corridor = {
      {{-1, -1, -1}, {6, 6, 0}}, {{-1, -1, -1}, {6, 0.5, 2}}, {{-1, 2.0, -1}, {6, 6, 2}}};
  RegisterParams params;
  params.residual = Residual::kPointToPlane;
  const std::vector<Vec3> partial =
      test::surface_points(corridor, s, Pose::Identity(), 0, 1, 20000);
  const PlaneTarget planes(test::surface_points(corridor, s, Pose::Identity(), 0, 2, 60000), s, 3);
  const RegisterResult r =
      register_samples(planes, prepare_point_samples(partial, s, params), Pose::Identity(), params);
  ASSERT_EQ(r.weak.size(), 1u);
  EXPECT_EQ(r.weak[0].name, "x");
}

TEST(PlaneRegistration, WithAPriorTheBestFixedRotationIsTrustedAtTheSamplesRadius) {
  // Exact hits, the first guess turned 1 degree in yaw about the samples' centroid, a prior that
  // pins every other direction. The result keeps the prior's share of the turn: with the
  // samples' best-fixed rotation trusted to registration_sigma at their RMS radius, and, the
  // other way, with rotations trusted by their information beside the floor's z.
  const Pose move = test::corner_room_move();
  RegisterParams params;
  params.residual = Residual::kPointToPlane;
  params.registration_sigma_m = 0.004;
  // The corner room and a dense patch of floor about its middle (as a stop sees the floor near
  // its rig): the floor's z is fixed far better than any rotation at the samples' radius.
  auto with_patch = [&](std::vector<Vec3> pts, const Pose& T, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.15, 0.15);
    for (int k = 0; k < 60000; ++k) pts.push_back(T * Vec3(1.28 + u(rng), 1.28 + u(rng), 0.0));
    return pts;
  };
  const std::vector<Vec3> partial =
      with_patch(test::surface_points(test::corner_room(), room(), Pose::Identity(), 0, 1, 3000),
                 Pose::Identity(), 3);
  const PlaneTarget planes(
      with_patch(test::surface_points(test::corner_room(), room(), move, 0, 2, 12000), move, 4),
      room(), 3);
  params.samples = partial.size();
  const PartialSamples samples = prepare_point_samples(partial, room(), params);
  const test::Spread spread = test::centroid_and_rms_radius(samples.points);
  const Vec3 c = spread.centroid;
  const double turn = 1 * kDeg, sigma_yaw = 0.75 * kDeg;
  const Pose yaw =
      Eigen::Translation3d(c) * Eigen::AngleAxisd(turn, Vec3::UnitZ()) * Eigen::Translation3d(-c);
  MotionPrior prior;
  prior.centre = c;
  prior.sigma << 1e-5, 1e-5, 1e-5, 1e-5, 1e-5, sigma_yaw;
  double kept[2] = {0, 0}, expected[2] = {0, 0};
  for (int at_radius : {0, 1}) {
    params.trust_rotations_at_radius = at_radius == 1;
    const RegisterResult r = register_samples(planes, samples, move * yaw, params, &prior);
    kept[at_radius] = test::yaw_left(r.T_working_partial, move, turn);
    expected[at_radius] = test::expected_yaw_kept(r.information, params.registration_sigma_m,
                                                  sigma_yaw, spread.radius, at_radius == 1);
    // Measured: 0.347 of the turn kept against 0.320 expected by information, 0.145 against 0.132
    // at the radius (the expectation is read from the information at the solution).
    EXPECT_NEAR(kept[at_radius] / expected[at_radius], 1.0, 0.15)
        << "kept " << kept[at_radius] << ", expected " << expected[at_radius] << ", at radius "
        << at_radius;
  }
  EXPECT_LT(kept[1], 0.7 * kept[0])
      << "kept " << kept[0] << " by information, " << kept[1] << " at the radius";
}

}  // namespace
}  // namespace evg::mapper
