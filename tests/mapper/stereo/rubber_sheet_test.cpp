// The rubber sheet: its field from exact displacements (algebra and gauge), its bilinear field,
// bad parameters, and on rendered views a camera shift that the reported calibration leaves
// out, which the field must recover and whose ranges it must repair with a 1-px fine search.
#include "evg/stereo/rubber_sheet.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "evg/core/error.hpp"
#include "evg/stereo/stereo.hpp"
#include "evg/testing/stereo_synthetic.hpp"

namespace evg::mapper {
namespace {

// Each camera's true error at a pixel [px].
using ErrorField = std::function<Vec2(int slot, const Vec2& pixel)>;

ErrorField uniform(const std::vector<Vec2>& error) {
  return [error](int slot, const Vec2&) { return error[std::size_t(slot)]; };
}

// A sample of camera `to`'s field as the matcher would report it, with every camera's true
// error E and the field F the view was corrected with: d = (E_to - F_to) - (E_from - F_from).
FineMatch sample(const RubberSheet& sheet, int from, int to, const Vec2& from_px, const Vec2& to_px,
                 const Vec2& direction, const ErrorField& error) {
  FineMatch m;
  m.from_slot = from, m.to_slot = to;
  m.from_pixel = from_px, m.nominal = to_px;
  m.track_direction = direction.normalized();
  m.displacement = (error(to, to_px) - sheet.offset(std::size_t(to), to_px)) -
                   (error(from, from_px) - sheet.offset(std::size_t(from), from_px));
  return m;
}

// One view's samples on a regular spread of pixels: from 0 into 1 and 2, 1 into 2, 2 into 1,
// with the track directions of the test rig (cam0 lower left, cam1 lower right, cam2 top: 0-1
// horizontal, the others at 60 degrees), each match `disparity` px along its track.
std::vector<FineMatch> exact_view(const RubberSheet& sheet, const ErrorField& error,
                                  double disparity = 0) {
  const Vec2 d01(1, 0), d02(0.5, -0.866), d12(-0.5, -0.866);
  std::vector<FineMatch> out;
  for (int y = 25; y < 220; y += 10)
    for (int x = 25; x < 300; x += 10) {
      const Vec2 p(x, y);
      out.push_back(sample(sheet, 0, 1, p, p - disparity * d01, d01, error));
      out.push_back(sample(sheet, 0, 2, p, p - disparity * d02, d02, error));
      out.push_back(sample(sheet, 1, 2, p, p - disparity * d12, d12, error));
      out.push_back(sample(sheet, 2, 1, p, p + disparity * d12, d12, error));
    }
  return out;
}

TEST(RubberSheet, ExactDisplacementsGiveTheShiftAcrossTheBaseline) {
  const RubberSheet empty(small_equilateral_rig(), {0, 1, 2}, RubberSheetParams{});
  EXPECT_EQ(empty.offset(1, Vec2(100, 100)), Vec2(0, 0));
  RubberSheet sheet(small_equilateral_rig(), {0, 1, 2}, RubberSheetParams{});
  // Camera 1 is off by 0.8 px across the 0-1 baseline: the gauge (reference fixed, the
  // range-scale mode at its smallest) leaves exactly that, and camera 2 at zero.
  const auto error = uniform({Vec2(0, 0), Vec2(0, 0.8), Vec2(0, 0)});
  sheet.add_view(exact_view(sheet, error));
  EXPECT_EQ(sheet.views(), 1);
  EXPECT_EQ(sheet.last_samples(), 4 * 28 * 20);
  for (const auto& p : {Vec2(10, 10), Vec2(160, 120), Vec2(300, 230)}) {
    EXPECT_NEAR(sheet.offset(1, p).x(), 0.0, 0.01);
    EXPECT_NEAR(sheet.offset(1, p).y(), 0.8, 0.01);
    EXPECT_NEAR(sheet.offset(2, p).norm(), 0.0, 0.01);
    EXPECT_EQ(sheet.offset(0, p), Vec2(0, 0));  // the reference is never corrected
  }
}

TEST(RubberSheet, FollowsAChangeWithItsMemory) {
  RubberSheetParams params;
  params.memory = 0.5;
  RubberSheet sheet(small_equilateral_rig(), {0, 1, 2}, params);
  const auto before = uniform({Vec2(0, 0), Vec2(0, 0.8), Vec2(0, 0)});
  const auto after = uniform({Vec2(0, 0), Vec2(0, -0.4), Vec2(0, 0)});
  for (int v = 0; v < 3; ++v) sheet.add_view(exact_view(sheet, before));
  // Displacements are measured against the field in use, so each view adds it back.
  EXPECT_NEAR(sheet.offset(1, Vec2(160, 120)).y(), 0.8, 0.01);
  for (int v = 0; v < 8; ++v) sheet.add_view(exact_view(sheet, after));
  // Weight 0.5^8 of the old evidence is left: within 0.01 px of the new shift.
  EXPECT_NEAR(sheet.offset(1, Vec2(160, 120)).y(), -0.4, 0.01);
}

// The per-cell depth mode of the test rig: camera 1 along (-1, 0), camera 2 along
// (-0.5, 0.866) (their epipoles from camera 0, equal baselines), together.
double depth_mode_component(const RubberSheet& sheet, std::size_t cell) {
  const Vec2 m1(-1, 0), m2(-0.5, 0.866);
  return (m1.dot(sheet.fields()[1].offset[cell]) + m2.dot(sheet.fields()[2].offset[cell])) /
         std::sqrt(2.0);
}

TEST(RubberSheet, HoldsTheDepthModeAtZero) {
  // Cameras 1 and 2 moved along their epipolar lines from camera 0 by an amount that varies
  // across the image (an inverse-depth error that grows to the right): all three cameras stay
  // consistent at each pixel, but matches 30 px along their tracks see the growth, which a
  // field free in that mode follows. The sheet must carry none of it.
  const ErrorField depth_error = [](int slot, const Vec2& p) {
    const double s = p.x() < 160 ? 0.0 : 0.02 * (p.x() - 160.0);
    return slot == 1 ? Vec2(-s, 0) : slot == 2 ? Vec2(-0.5 * s, 0.866 * s) : Vec2(0, 0);
  };
  RubberSheet sheet(small_equilateral_rig(), {0, 1, 2}, RubberSheetParams{});
  for (int v = 0; v < 4; ++v) sheet.add_view(exact_view(sheet, depth_error, 30.0));
  // (Without the hold, depth_mode_weight = 0, the largest cell's component is 0.024 px.)
  for (std::size_t c = 0; c < sheet.fields()[1].offset.size(); ++c)
    EXPECT_LT(std::abs(depth_mode_component(sheet, c)), 0.002) << "cell " << c;
}

TEST(RubberSheet, FieldIsBilinearBetweenCellCentresAndConstantBeyond) {
  RubberSheetField f;
  f.width = 40, f.height = 20, f.cells_x = 2, f.cells_y = 1;
  f.offset = {Vec2(1, 0), Vec2(3, -2)};
  EXPECT_EQ(f.cell_centre(0, 0), Vec2(9.5, 9.5));
  EXPECT_EQ(f.cell_centre(1, 0), Vec2(29.5, 9.5));
  EXPECT_NEAR((f.at(Vec2(9.5, 3)) - Vec2(1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((f.at(Vec2(19.5, 9.5)) - Vec2(2, -1)).norm(), 0, 1e-12);
  EXPECT_NEAR((f.at(Vec2(0, 0)) - Vec2(1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((f.at(Vec2(39, 19)) - Vec2(3, -2)).norm(), 0, 1e-12);
}

TEST(RubberSheet, RejectsBadParameters) {
  RubberSheetParams p;
  p.cells_x = 0;
  EXPECT_THROW(p.validate(), InputError);
  p = {};
  p.memory = 1.5;
  EXPECT_THROW(p.validate(), InputError);
  p = {};
  p.ridge = 0;
  EXPECT_THROW(p.validate(), InputError);
  EXPECT_THROW(RubberSheet(small_equilateral_rig(), {0}, RubberSheetParams{}), InputError);
  EXPECT_THROW(RubberSheet(small_equilateral_rig(), {0, 5}, RubberSheetParams{}), InputError);
  StereoParams two;
  two.cameras = {0, 1};
  const StereoRanger ranger(small_equilateral_rig(), two);
  RubberSheet other(small_equilateral_rig(), {0, 1, 2}, RubberSheetParams{});
  EXPECT_THROW((void)ranger.range_images({}, Pose::Identity(), "v", other), ShapeError);
}

// Rendered: camera 1 (lower right) shows its content 2 px lower than the reported
// calibration says (across the 0-1 baseline, so the field can see all of it).
constexpr double kShiftPx = 2.0;

Pose view_pose(int k) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.06 * ((k % 3) - 1), Vec3::UnitZ()).toRotationMatrix();
  T.translation() = Vec3(-0.25 * k, 0.04 * (k % 2), 0.0);
  return T;
}

struct RenderedRun {
  std::vector<Pose> poses;
  std::vector<SyntheticShot> shots;
};

const RenderedRun& rendered_run() {
  static const RenderedRun run = [] {
    RenderedRun r;
    const Rig rig = small_equilateral_rig();
    const std::vector<SyntheticCameraEffects> fx = {{0, {0, 0}}, {0, {0, kShiftPx}}, {0, {0, 0}}};
    const SyntheticScene scene = SyntheticScene::corridor(-0.5, 4.5, 1.0);
    for (int k = 0; k < 8; ++k) {
      r.poses.push_back(view_pose(k));
      r.shots.push_back(render_synthetic(scene, rig, r.poses.back(), fx));
    }
    return r;
  }();
  return run;
}

StereoParams radius(int fine_radius_px) {
  StereoParams p;
  p.max_features = 1200;
  p.fine_radius_px = fine_radius_px;
  return p;
}

TEST(RubberSheet, RecoversAShiftTheCalibrationLeftOutAndRepairsTheRanges) {
  const Rig rig = small_equilateral_rig();
  const RenderedRun& run = rendered_run();
  const StereoRanger ranger(rig, radius(1));
  RubberSheet sheet = ranger.make_rubber_sheet(RubberSheetParams{});
  double with_sheet = 0, without = 0;
  const std::size_t n = run.shots.size(), judged = 2;  // the last views, once the field has formed
  for (std::size_t k = 0; k < n; ++k) {
    const ViewRanges r = ranger.range_images(run.shots[k].images, run.poses[k], "v", sheet);
    if (k + judged < n) continue;
    const ViewRanges plain = ranger.range_images(run.shots[k].images, run.poses[k], "v");
    with_sheet += synthetic_correct_fraction(r, rig, run.shots[k], run.poses[k]) / double(judged);
    without += synthetic_correct_fraction(plain, rig, run.shots[k], run.poses[k]) / double(judged);
  }
  // The field: camera 1 shifted down by the shift wherever features support it, camera 2 not.
  int supported = 0;
  for (std::size_t slot = 1; slot < 3; ++slot) {
    const RubberSheetField& f = sheet.fields()[slot];
    const Vec2 truth = slot == 1 ? Vec2(0, kShiftPx) : Vec2(0, 0);
    for (std::size_t c = 0; c < f.offset.size(); ++c) {
      if (f.support[c] < 20) continue;
      ++supported;
      EXPECT_LT((f.offset[c] - truth).norm(), 0.3) << "slot " << slot << " cell " << c;
    }
  }
  EXPECT_GT(supported, 40);
  // With the field a 1-px search ranges like a correct calibration; without, it cannot reach.
  EXPECT_GE(with_sheet, 0.9);
  EXPECT_GT(with_sheet, without + 0.1);
}

}  // namespace
}  // namespace evg::mapper
