// Range scoring on a tiny data set whose truth is known by construction: a wall 2 m away,
// carpet on the left half of the image, walls on the right.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "evg/core/error.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/image_io.hpp"
#include "evg/metrics/range_score.hpp"
#include "evg/test/temp_dir.hpp"
#include "tiny_truth_dataset.hpp"

namespace evg::metrics {
namespace {

constexpr double kZ = kTinyDepth;

// A feature at pixel (x, y) of camera 0 whose best z-depth is kZ + dz.
evg::RangedFeature feature(const Rig& rig, int x, int y, double dz) {
  const CameraModel& m = rig.cameras[0].model;
  evg::RangedFeature f;
  f.camera = 0;
  f.pixel = Vec2(x, y);
  const Vec3 d = Vec3((x - m.cx) / m.fx, (y - m.cy) / m.fy, 1).normalized();
  f.ranges = {0.5f, float((kZ + dz) / d.z()), 9.0f};
  f.costs = {60, 1, 60};  // symmetric: the refined best range is the hypothesis itself
  f.best = 1;
  return f;
}

TEST(RangeScore, CorrectWithinOnePixelOfDisparityByMaterial) {
  test::TempDir dir;
  const Rig rig = write_tiny_truth_dataset(dir.path());
  const double tol = kZ * kZ / (rig.cameras[0].model.fx * 0.12);  // equilateral: b = 0.12 m
  io::RangesFile file;
  evg::ViewRanges view;
  view.view_id = "v000";
  view.features = {feature(rig, 10, 20, 0.5 * tol),  feature(rig, 12, 20, -0.9 * tol),
                   feature(rig, 14, 20, 1.5 * tol),  feature(rig, 40, 20, 0.1 * tol),
                   feature(rig, 44, 20, -3.0 * tol), feature(rig, 5, 5, 0.0)};
  view.features.push_back(feature(rig, 50, 30, 0.0));
  view.features.back().best = -1;  // no range: counted, and wrong
  file.views.push_back(view);
  const RangeScore s = score_ranges(file, dir.path(), RangeScoreParams{});
  EXPECT_EQ(s.no_truth, 1u);
  EXPECT_EQ(s.overall.features, 6u);
  EXPECT_EQ(s.overall.correct, 3u);
  EXPECT_EQ(s.overall.unranged, 1u);
  EXPECT_DOUBLE_EQ(s.by_material.at("carpet").correct_fraction(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.by_material.at("walls").correct_fraction(), 1.0 / 3.0);
  // Errors of the five ranged features in pixels of disparity: 0.1 0.5 0.9 1.5 3.0.
  EXPECT_NEAR(s.overall.error_px_percentiles[0], 0.9, 1e-3);
  EXPECT_NEAR(s.overall.error_m_percentiles[0], 0.9 * tol, 1e-4);
  // A looser tolerance accepts the 1.5 px one too.
  RangeScoreParams loose;
  loose.tolerance_px = 2.0;
  EXPECT_EQ(score_ranges(file, dir.path(), loose).overall.correct, 4u);
  EXPECT_EQ(s.outside_search, 0u);
  // A surface nearer than the first hypothesis: no range on the curve could be right.
  io::RangesFile near = file;
  evg::RangedFeature& f = near.views[0].features[0];
  for (float& r : f.ranges) r += 10.0f;
  const RangeScore sn = score_ranges(near, dir.path(), RangeScoreParams{});
  EXPECT_EQ(sn.outside_search, 1u);
  EXPECT_EQ(sn.overall.features, 5u);
  EXPECT_EQ(sn.overall.correct, 2u);
  EXPECT_DOUBLE_EQ(sn.correct_fraction_with_outside(), 2.0 / 6.0);
  const std::string json = range_score_to_json(s);
  EXPECT_NE(json.find("\"correct_fraction\""), std::string::npos);
  EXPECT_NE(json.find("\"by_material\""), std::string::npos);
}

TEST(RangeScore, UnknownViewAndBadParametersAreErrors) {
  test::TempDir dir;
  (void)write_tiny_truth_dataset(dir.path());
  io::RangesFile file;
  file.views.push_back({"v999", {}});
  EXPECT_THROW((void)score_ranges(file, dir.path(), RangeScoreParams{}), InputError);
  RangeScoreParams bad;
  bad.tolerance_px = 0;
  EXPECT_THROW(bad.validate(), InputError);
}

}  // namespace
}  // namespace evg::metrics
