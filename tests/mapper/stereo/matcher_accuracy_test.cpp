// Ranges on analytic scenes with known depth: trinocular, binocular, a camera brighter than
// the others (the mean-difference term) and a camera shifted by an uncalibrated 1.5 px (the
// fine search).
#include <gtest/gtest.h>

#include <cmath>

#include "evg/stereo/stereo.hpp"
#include "evg/testing/stereo_synthetic.hpp"

namespace evg::mapper {
namespace {

double correct_fraction(const ViewRanges& ranges, const Rig& rig, const SyntheticShot& shot,
                        double tol_px = 1.0) {
  return synthetic_correct_fraction(ranges, rig, shot, Pose::Identity(), tol_px);
}

StereoParams quick_params() {
  StereoParams p;
  p.max_features = 400;
  return p;
}

TEST(MatcherAccuracy, TrinocularWallIsRangedCorrectly) {
  const Rig rig = small_equilateral_rig();
  const auto shot = render_synthetic(SyntheticScene::wall(2.5), rig, Pose::Identity());
  const StereoRanger ranger(rig, quick_params());
  const ViewRanges r = ranger.range_images(shot.images, Pose::Identity(), "wall");
  ASSERT_EQ(r.features.size(), 400u);
  EXPECT_GE(correct_fraction(r, rig, shot), 0.97);
  for (const auto& f : r.features) {
    ASSERT_EQ(f.ranges.size(), f.costs.size());
    for (std::size_t h = 1; h < f.ranges.size(); ++h) ASSERT_LT(f.ranges[h - 1], f.ranges[h]);
  }
}

TEST(MatcherAccuracy, CorridorAllCamerasContribute) {
  const Rig rig = small_equilateral_rig();
  const auto shot =
      render_synthetic(SyntheticScene::corridor(-0.5, 4.0, 1.2), rig, Pose::Identity());
  const StereoRanger ranger(rig, quick_params());
  const ViewRanges r = ranger.range_images(shot.images, Pose::Identity(), "corridor");
  int per_camera[3] = {0, 0, 0};
  for (const auto& f : r.features) ++per_camera[f.camera];
  for (int c = 0; c < 3; ++c) EXPECT_GT(per_camera[c], 40) << "camera " << c;
  EXPECT_GE(correct_fraction(r, rig, shot), 0.9);
}

TEST(MatcherAccuracy, BinocularPairWorks) {
  const Rig rig = small_equilateral_rig();
  const auto shot = render_synthetic(SyntheticScene::wall(2.0), rig, Pose::Identity());
  StereoParams p = quick_params();
  p.cameras = {0, 1};
  const StereoRanger ranger(rig, p);
  const ViewRanges r = ranger.range_images(shot.images, Pose::Identity(), "pair");
  ASSERT_FALSE(r.features.empty());
  for (const auto& f : r.features) ASSERT_TRUE(f.camera == 0 || f.camera == 1);
  EXPECT_GE(correct_fraction(r, rig, shot), 0.9);
}

TEST(MatcherAccuracy, MeanTermAbsorbsABrighterCamera) {
  const Rig rig = small_equilateral_rig();
  const std::vector<SyntheticCameraEffects> fx = {{0, {0, 0}}, {18, {0, 0}}, {-12, {0, 0}}};
  const auto shot = render_synthetic(SyntheticScene::wall(2.5, 0.03), rig, Pose::Identity(), fx);
  StereoParams with = quick_params(), without = quick_params();
  without.mean_clip = 0;
  const auto r_with = StereoRanger(rig, with).range_images(shot.images, Pose::Identity(), "w");
  const auto r_without =
      StereoRanger(rig, without).range_images(shot.images, Pose::Identity(), "wo");
  const double c_with = correct_fraction(r_with, rig, shot);
  EXPECT_GE(c_with, 0.95);
  // The brightness difference stays in the plain SSD's minimum, never in the clipped one.
  double min_with = 0, min_without = 0;
  for (const auto& f : r_with.features) min_with += f.costs[f.best];
  for (const auto& f : r_without.features) min_without += f.costs[f.best];
  EXPECT_GT(min_without / r_without.features.size(), 100.0 + min_with / r_with.features.size());
}

TEST(MatcherAccuracy, FineSearchRecoversAnUncalibratedShift) {
  const Rig rig = small_equilateral_rig();
  const std::vector<SyntheticCameraEffects> fx = {{0, {0, 0}}, {0, {0.0, 1.3}}, {0, {1.3, 0.0}}};
  const auto shot = render_synthetic(SyntheticScene::wall(2.5, 0.006), rig, Pose::Identity(), fx);
  StereoParams fine = quick_params(), none = quick_params();
  none.fine_radius_px = 0;
  const auto r_fine = StereoRanger(rig, fine).range_images(shot.images, Pose::Identity(), "f");
  const auto r_none = StereoRanger(rig, none).range_images(shot.images, Pose::Identity(), "n");
  // The shift itself moves the best range by up to a pixel of disparity, so judge at two.
  const double c_fine = correct_fraction(r_fine, rig, shot, 2.0);
  const double c_none = correct_fraction(r_none, rig, shot, 2.0);
  EXPECT_GE(c_fine, 0.85);
  EXPECT_GT(c_fine, c_none + 0.1);
}

}  // namespace
}  // namespace evg::mapper
