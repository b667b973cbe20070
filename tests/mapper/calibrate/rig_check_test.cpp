// The guard on self-calibration: how far a correction moves the image (known answers), a fit
// beyond the tolerance refused, a fit that mends a real error kept, and a rig moved along a
// direction the matches cannot see (a common convergence: the cameras agree, the floor does
// not) refused.
#include "evg/calibrate/rig_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "evg/core/error.hpp"
#include "evg/stereo/stereo.hpp"
#include "evg/testing/stereo_synthetic.hpp"
#include "test_rigs.hpp"

namespace evg::mapper {
namespace {

constexpr double kFloorZ = -0.5;  // the rig 0.5 m above the floor, as the robot's

using test::miscalibrated;

/// Every camera turned toward the rig's centre by `px` pixels: an offset in inverse depth that
/// keeps every trinocular match consistent.
Rig converged(const Rig& rig, double px) {
  Rig r = rig;
  for (RigCamera& cam : r.cameras) {
    const Vec3 toward_centre = -cam.T_rig_camera.translation().normalized();
    const Vec3 axis = Vec3::UnitX().cross(toward_centre).normalized();
    cam.T_rig_camera.linear() =
        Eigen::AngleAxisd(px / cam.model.fx, axis).toRotationMatrix() * cam.T_rig_camera.linear();
  }
  return r;
}

/// Glimpses of a textured corridor (floor, walls, an end wall) looking down by `pitch` at
/// each of `yaws`, as check views.
std::vector<CheckShot> corridor_shots(const Rig& truth, const std::vector<double>& yaws,
                                      double pitch) {
  SyntheticScene scene = SyntheticScene::corridor(kFloorZ, 4.0, 1.0);
  for (SyntheticPlane& p : scene.planes) p.texture_cell_m = 0.03;  // like the projector's mottle
  std::vector<CheckShot> shots;
  for (double yaw : yaws) {
    CheckShot s;
    s.T_world_rig.linear() =
        (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()))
            .toRotationMatrix();
    s.raw = render_synthetic(scene, truth, s.T_world_rig).images;
    shots.push_back(std::move(s));
  }
  return shots;
}

SelfCalibrationParams fast_params() {
  SelfCalibrationParams p;
  p.stereo.max_features = 1500;
  return p;
}

TEST(CorrectionSize, IsHowFarThePixelsMove) {
  const Rig rig = small_equilateral_rig();
  const RigCamera& cam = rig.cameras[0];
  EXPECT_LT(correction_size_px(cam, cam), 1e-9);
  // A k1 change of 2 px at the corner moves the corner by 2 px (to first order).
  CameraCorrection k1;
  k1.k1_px = 2.0;
  EXPECT_NEAR(correction_size_px(cam, apply_correction(cam, k1)), 2.0, 0.1);
  // A turn about the optical y axis by 1.5 px at the centre moves the corner of the ideal
  // image by f theta * |(1 + x^2, x y)| at normalised corner coordinates (x, y).
  CameraCorrection turn;
  turn.rotation_px = Vec3(0, 1.5, 0);
  const double x = 0.5 * cam.model.width / cam.model.fx, y = 0.5 * cam.model.height / cam.model.fy;
  const double expected = 1.5 * std::hypot(1 + x * x, x * y);
  EXPECT_NEAR(correction_size_px(cam, apply_correction(cam, turn)), expected, 0.02 * expected);
}

TEST(DecideRig, RefusesAFitBeyondTheTolerance) {
  const Rig reported = small_equilateral_rig();
  Rig fitted = reported;
  CameraCorrection big;
  big.k1_px = -5.0;
  fitted.cameras[1] = apply_correction(reported.cameras[1], big);
  RigCheckParams check;
  check.tolerance_px = 3.0;
  const RigChoice c = decide_rig(reported, fitted, {}, kFloorZ, fast_params(), check);
  EXPECT_FALSE(c.kept_fitted);
  ASSERT_EQ(c.correction_px.size(), 3u);
  EXPECT_LT(c.correction_px[0], 1e-9);
  EXPECT_NEAR(c.correction_px[1], 5.0, 0.5);  // 5.4: k1 acts more than linearly
  EXPECT_NE(c.reason.find("cam1"), std::string::npos) << c.reason;
  EXPECT_NE(c.reason.find("tolerance"), std::string::npos) << c.reason;
  EXPECT_EQ(c.reported.views, 0);  // nothing to match on
  // Without a limit the same fit goes on to the check, which needs views.
  check.tolerance_px = 0.0;
  const RigChoice unlimited = decide_rig(reported, fitted, {}, kFloorZ, fast_params(), check);
  EXPECT_FALSE(unlimited.kept_fitted);
  EXPECT_EQ(unlimited.reason, "there is no view to check the fit on");
}

/// The truth off by about the two pixels a reported calibration is stated to be off by.
Rig reported_rig(const Rig& truth) {
  const Rig r = miscalibrated(truth, 0.8);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double px = correction_size_px(r.cameras[i], truth.cameras[i]);
    EXPECT_GT(px, 1.0);
    EXPECT_LT(px, 2.5);
  }
  return r;
}

TEST(DecideRig, KeepsAFitThatMendsARealError) {
  const Rig truth = small_equilateral_rig();
  const Rig reported = reported_rig(truth);
  // A fit that found the truth, checked on glimpses of a corridor.
  const RigChoice c = decide_rig(reported, truth, corridor_shots(truth, {0.2, -0.25}, 0.2), kFloorZ,
                                 fast_params(), {});
  EXPECT_TRUE(c.kept_fitted) << c.reason;
  EXPECT_LT(c.fitted.median_cost, c.reported.median_cost);
  EXPECT_GE(c.fitted.floor_fraction(), c.reported.floor_fraction());
  EXPECT_GT(c.reported.features, 1000);
  EXPECT_EQ(c.reported.views, 2);
  // The correction is the reported rig's error, within the stated 2 px.
  for (double px : c.correction_px) EXPECT_LT(px, 2.5);
}

TEST(DecideRig, RefusesARigTheMatchesLikeButTheFloorDoesNot) {
  const Rig truth = small_equilateral_rig();
  const Rig reported = reported_rig(truth);
  // Perfect but for a common convergence of 1.5 px: every match is as consistent as with the
  // truth, every range is biased.
  const Rig misled = converged(truth, 1.5);
  RigCheckParams check;
  check.tolerance_px = 0.0;  // the check alone
  const RigChoice c = decide_rig(reported, misled, corridor_shots(truth, {0.2, -0.25}, 0.2),
                                 kFloorZ, fast_params(), check);
  // The matches alone would take it: this is why the floor is checked too.
  EXPECT_LT(c.fitted.median_cost, c.reported.median_cost);
  EXPECT_LT(c.fitted.floor_fraction(), 0.5 * c.reported.floor_fraction());
  EXPECT_FALSE(c.kept_fitted);
  EXPECT_EQ(c.reason.find("the fitted rig puts fewer ranges at the floor height"), 0u) << c.reason;
}

/// 24 stops of 4 headings (the suite's full-size worlds), then 2 overhead views.
io::Dataset four_headings() {
  io::Dataset d;
  for (int i = 0; i < 98; ++i) {
    io::ViewRecord v;
    v.kind = i < 96 ? io::ViewKind::kGround : io::ViewKind::kOverhead;
    v.stop = i < 96 ? i / 4 : -1;
    if (i < 96) v.textured = {"a.png", "b.png", "c.png"};
    d.views.push_back(v);
  }
  return d;
}

TEST(SelfCalibrationViews, TheDefaultSeesTwoHeadingsSpreadSeesAll) {
  const io::Dataset d = four_headings();
  SelfCalibrationParams params;
  std::set<std::size_t> headings;
  for (std::size_t v : self_calibration_views(d, params)) headings.insert(v % 4);
  EXPECT_EQ(headings, (std::set<std::size_t>{1, 3}));  // side on, what failed in corridors
  params.spread_headings = true;
  const auto spread = self_calibration_views(d, params);
  ASSERT_EQ(spread.size(), 16u);
  headings.clear();
  for (std::size_t k = 0; k < spread.size(); ++k) {
    headings.insert(spread[k] % 4);
    if (k > 0) EXPECT_GT(spread[k], spread[k - 1]);
  }
  EXPECT_EQ(headings.size(), 4u);
  EXPECT_GE(spread.back(), 90u);  // to the end of the run
}

TEST(CheckViews, SkipTheFitsViewsAndSpreadOverHeadings) {
  const io::Dataset d = four_headings();
  // The fit's 16 views of 96 (self-calibration's pick) are all at headings 1 and 3.
  const std::vector<std::size_t> used = self_calibration_views(d, SelfCalibrationParams{});
  const auto views = check_views(d, used, 8);
  ASSERT_EQ(views.size(), 8u);
  std::set<std::size_t> headings;
  for (std::size_t k = 0; k < views.size(); ++k) {
    EXPECT_LT(views[k], 96u);
    EXPECT_EQ(std::count(used.begin(), used.end(), views[k]), 0);
    if (k > 0) EXPECT_GT(views[k], views[k - 1]);
    headings.insert(views[k] % 4);
  }
  EXPECT_EQ(headings.size(), 4u);
  EXPECT_GE(views.back(), 84u);  // to the end of the run
  EXPECT_EQ(check_views(d, used, 500).size(), 80u);
}

TEST(RigCheckParams, RefusesBadValues) {
  RigCheckParams p;
  p.tolerance_px = -1;
  EXPECT_THROW(p.validate(), InputError);
  p = {};
  p.views = 0;
  EXPECT_THROW(p.validate(), InputError);
  p = {};
  p.floor_tolerance_m = 0;
  EXPECT_THROW(p.validate(), InputError);
  EXPECT_THROW((void)decide_rig(small_equilateral_rig(), Rig{}, {}, kFloorZ, fast_params(), {}), InputError);
}

}  // namespace
}  // namespace evg::mapper
