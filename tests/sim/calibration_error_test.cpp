#include <gtest/gtest.h>

#include <cmath>

#include "evg/core/error.hpp"
#include "evg/sim/calibration.hpp"
#include "evg/sim/simulate_random.hpp"

namespace evg::sim {
namespace {

Rig nominal_rig() { return make_equilateral_rig({}); }

/// Rectification error measured independently: world points in front of the camera are
/// projected with the true model (the raw pixel), rectified with the reported model, and
/// compared with where the reported geometry predicts them in the rectified image.
double projected_residual_px(const RigCamera& truth, const RigCamera& reported, int points) {
  SeededStream rng(99);
  const CameraModel ideal = reported.model.undistorted();
  double worst = 0;
  for (int n = 0; n < points; ++n) {
    const Vec2 target(rng.uniform(-0.5, truth.model.width - 0.5),
                      rng.uniform(-0.5, truth.model.height - 0.5));
    const double depth = rng.uniform(0.3, 10.0);
    const Vec3 p_rig = truth.T_rig_camera * (truth.model.ray(target) * depth);
    const auto raw = truth.model.project(truth.T_rig_camera.inverse() * p_rig);
    const Vec3 p_reported = reported.T_rig_camera.inverse() * p_rig;
    const auto predicted = ideal.project(p_reported);
    const auto observed = ideal.project(reported.model.ray(*raw));
    worst = std::max(worst, (*predicted - *observed).norm());
  }
  return worst;
}

TEST(Calibration, ResidualIsWithinTheBoundAndNearIt) {
  ImperfectionParams p;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const TrueCameras truth = draw_true_cameras(nominal_rig(), p, seed);
    const ReportedCalibration rep = report_calibration(truth.rig, 2.0, seed);
    ASSERT_EQ(rep.residual_px.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_LE(rep.residual_px[i], 2.0 + 1e-9);
      EXPECT_GE(rep.residual_px[i], 0.75 * 2.0 - 0.01);
      const double independent =
          projected_residual_px(truth.rig.cameras[i], rep.rig.cameras[i], 4000);
      EXPECT_LE(independent, 2.0 * 1.02) << "seed " << seed << " camera " << i;
      EXPECT_GE(independent, 0.5 * rep.residual_px[i]);
      // The reported calibration really is different from the truth.
      EXPECT_NE(rep.rig.cameras[i].model.cx, truth.rig.cameras[i].model.cx);
    }
    EXPECT_DOUBLE_EQ(rep.max_residual_px,
                     *std::max_element(rep.residual_px.begin(), rep.residual_px.end()));
  }
}

TEST(Calibration, ZeroBoundReportsTheTruth) {
  const TrueCameras truth = draw_true_cameras(nominal_rig(), {}, 5);
  const ReportedCalibration rep = report_calibration(truth.rig, 0.0, 5);
  EXPECT_LT(rep.max_residual_px, 1e-9);  // only the undistortion iteration's rounding
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(rep.rig.cameras[i].model.k1, truth.rig.cameras[i].model.k1);
    EXPECT_TRUE(rep.rig.cameras[i].T_rig_camera.isApprox(truth.rig.cameras[i].T_rig_camera, 0));
  }
}

TEST(Calibration, ImperfectionsStayWithinTheirBounds) {
  ImperfectionParams p;
  const Rig nominal = nominal_rig();
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const TrueCameras t = draw_true_cameras(nominal, p, seed);
    for (std::size_t i = 0; i < 3; ++i) {
      const RigCamera& c = t.rig.cameras[i];
      const RigCamera& n = nominal.cameras[i];
      EXPECT_LE(std::abs(c.model.k1), p.k1_max);
      EXPECT_LE(std::abs(c.model.cx - n.model.cx), p.principal_offset_px);
      EXPECT_LE(std::abs(c.model.cy - n.model.cy), p.principal_offset_px);
      const Mat3 dR = n.T_rig_camera.linear().transpose() * c.T_rig_camera.linear();
      EXPECT_LE(rotation_angle(dR), std::sqrt(3.0) * p.misalignment_rad + 1e-12);
      EXPECT_GT(rotation_angle(dR), 0.0);
      EXPECT_EQ(c.T_rig_camera.translation(), n.T_rig_camera.translation());
      const auto& r = t.response[i];
      for (int ch = 0; ch < 3; ++ch) EXPECT_LE(std::abs(r.gamma[ch] - 1.0), p.gamma_spread);
      EXPECT_EQ(r.noise_sigma, p.noise_sigma);
      EXPECT_GE(r.blur_x_px, 0.0);
      EXPECT_LE(r.blur_y_px, p.blur_px);
    }
  }
}

TEST(Calibration, SwitchesTurnEachImperfectionOff) {
  const Rig nominal = nominal_rig();
  ImperfectionParams p;
  p.distortion = false;
  p.gamma = false;
  TrueCameras t = draw_true_cameras(nominal, p, 3);
  const TrueCameras all = draw_true_cameras(nominal, ImperfectionParams{}, 3);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(t.rig.cameras[i].model.k1, 0.0);
    EXPECT_EQ(t.response[i].gamma, Vec3(1, 1, 1));
    // The others are drawn exactly as with every switch on.
    EXPECT_EQ(t.rig.cameras[i].model.cx, all.rig.cameras[i].model.cx);
    EXPECT_EQ(t.response[i].blur_x_px, all.response[i].blur_x_px);
  }
  p = ImperfectionParams{};
  p.distortion = p.principal_offset = p.misalignment = p.gamma = p.noise = p.blur = false;
  t = draw_true_cameras(nominal, p, 3);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(t.rig.cameras[i].T_rig_camera.isApprox(nominal.cameras[i].T_rig_camera, 0));
    EXPECT_EQ(t.rig.cameras[i].model.cx, nominal.cameras[i].model.cx);
    EXPECT_EQ(t.response[i].noise_sigma, 0.0);
    EXPECT_EQ(t.response[i].blur_y_px, 0.0);
  }
}

TEST(Calibration, ResidualOfTheTruthIsZeroAndOfAShiftIsTheShift) {
  const Rig rig = nominal_rig();
  EXPECT_NEAR(rectification_residual_px(rig.cameras[0], rig.cameras[0]), 0.0, 1e-9);
  RigCamera shifted = rig.cameras[0];
  shifted.model.cx += 1.5;  // a principal-point error moves every pixel by the same 1.5 px
  EXPECT_NEAR(rectification_residual_px(rig.cameras[0], shifted), 1.5, 1e-6);
}

TEST(Calibration, BadParamsAreNamed) {
  ImperfectionParams p;
  p.k1_max = -0.1;
  try {
    (void)draw_true_cameras(nominal_rig(), p, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "k1_max");
  }
  EXPECT_THROW((void)report_calibration(nominal_rig(), std::nan(""), 1), InputError);
}

}  // namespace
}  // namespace evg::sim
