// The interest operator: the viewing-direction assignment (three 120-degree sectors for the
// equilateral head, two halves for a pair), and variance maxima with suppression.
#include <gtest/gtest.h>

#include <cmath>

#include "evg/core/error.hpp"
#include "evg/stereo/interest.hpp"
#include "evg/testing/stereo_synthetic.hpp"

namespace evg::mapper {
namespace {

Rig small_rig() {
  EquilateralRigParams p;
  p.width = 160;
  p.height = 160;  // square images: the sectors are exactly 120 degrees
  return make_equilateral_rig(p);
}

TEST(Sectors, EquilateralHeadSplitsIntoThree120DegreeSectors) {
  const Rig rig = small_rig();
  const SectorMaps s = assign_sectors(rig, {0, 1, 2}, 6, 12.0);
  ASSERT_EQ(s.owner.size(), 3u);
  const CameraModel& m = rig.cameras[0].model;
  // On a ring around the centre, who owns each direction (camera 0's image; parallel cameras
  // see the same direction at the same pixel).
  int counts[3] = {0, 0, 0};
  double sum_cos[3] = {0, 0, 0}, sum_sin[3] = {0, 0, 0};
  for (int k = 0; k < 360; ++k) {
    const double a = k * M_PI / 180.0;
    const int x = int(std::lround(m.cx + 50 * std::cos(a))),
              y = int(std::lround(m.cy - 50 * std::sin(a)));
    const int o = s.owner[0].at(x, y);
    ASSERT_LT(o, 3);
    ++counts[o];
    sum_cos[o] += std::cos(a), sum_sin[o] += std::sin(a);
  }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(counts[c], 120, 8) << "camera " << c;
  // Top camera (2) looks for its matches upward in the others: it owns the lower sector;
  // lower-left camera 0 owns the right, lower-right camera 1 the left.
  EXPECT_NEAR(std::atan2(sum_sin[2], sum_cos[2]) * 180 / M_PI, -90, 6);
  EXPECT_NEAR(std::atan2(sum_sin[0], sum_cos[0]) * 180 / M_PI, 30, 6);
  EXPECT_NEAR(std::atan2(sum_sin[1], sum_cos[1]) * 180 / M_PI, 150, 6);
  // Every camera's map agrees on the owner of a direction seen by all (parallel cameras).
  for (int y = 20; y < 140; y += 7)
    for (int x = 20; x < 140; x += 7) {
      EXPECT_EQ(s.owner[0].at(x, y), s.owner[1].at(x, y));
      EXPECT_EQ(s.owner[0].at(x, y), s.owner[2].at(x, y));
    }
}

TEST(Sectors, PairSplitsIntoHalves) {
  const Rig rig = small_rig();
  const SectorMaps s = assign_sectors(rig, {0, 1}, 6, 12.0);
  const CameraModel& m = rig.cameras[0].model;
  // Camera 0 is on the left: its matches run left in camera 1, so it owns the right half.
  EXPECT_EQ(s.owner[0].at(int(m.cx) + 40, int(m.cy)), 0);
  EXPECT_EQ(s.owner[0].at(int(m.cx) - 40, int(m.cy)), 1);
}

TEST(Sectors, VisibleRangeIsNearerFarFromTheEdge) {
  const Rig rig = small_rig();
  const CameraModel& m = rig.cameras[0].model;
  auto dir = [&](double x, double y) {
    return Vec3(rig.cameras[0].T_rig_camera.linear() * m.ray(Vec2(x, y)));
  };
  // From camera 0, camera 1 sees the ray's track run left: a right-side pixel stays visible nearer.
  const double right = nearest_visible_range(rig, 0, 1, dir(140, 80), 4, 12);
  const double left = nearest_visible_range(rig, 0, 1, dir(20, 80), 4, 12);
  EXPECT_LT(right, left);
  // Pixel 140 has 140 - 4 px of room: visible from z = f b / 136 on.
  const double z = m.fx * 0.12 / (140 - (4 - 0.5));
  EXPECT_NEAR(right * dir(140, 80).normalized().dot(rig.cameras[0].T_rig_camera.linear().col(2)), z,
              0.01 * z);
}

TEST(Interest, MaximaOfVarianceWithSuppression) {
  MatchImage img(60, 40, 4, 3);
  // Three bright dots on black; the strongest is the largest.
  auto dot = [&](int cx, int cy, int r, float v) {
    for (int y = cy - r; y <= cy + r; ++y)
      for (int x = cx - r; x <= cx + r; ++x)
        for (int c = 0; c < 3; ++c) img.at(x, y)[c] = v;
  };
  dot(15, 15, 1, 200), dot(40, 20, 0, 250), dot(30, 30, 1, 90);
  SectorMaps s;
  s.cameras = {0};
  s.owner.emplace_back(60, 40, 1, std::uint8_t(0));
  StereoParams p;
  p.variance_radius_px = 2, p.nms_radius_px = 2;
  p.max_features = 2;
  const auto pts = pick_interest_points({img}, s, p, 5);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_GE(pts[0].variance, pts[1].variance);
  // Every 5x5 box holding the whole 3x3 dot ties; the first in raster order wins.
  EXPECT_EQ(pts[0].x, 14);
  EXPECT_EQ(pts[0].y, 14);
  p.max_features = 100;
  const auto all = pick_interest_points({img}, s, p, 5);
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = i + 1; j < all.size(); ++j)
      EXPECT_TRUE(std::abs(all[i].x - all[j].x) > p.nms_radius_px ||
                  std::abs(all[i].y - all[j].y) > p.nms_radius_px);
  // Pixels the camera does not own give no features.
  s.owner[0] = Image<std::uint8_t>(60, 40, 1, kNoOwner);
  EXPECT_TRUE(pick_interest_points({img}, s, p, 5).empty());
}

// Strong dots crowd the left half, faint ones the right: the strongest-overall budget takes
// only strong ones; round-robin over cells takes every cell's best before any second best.
TEST(Interest, SpreadCellsTakeEveryCellsStrongestFirst) {
  MatchImage img(96, 32, 4, 3);
  for (int y = 8; y < 32; y += 8)
    for (int x = 8; x < 96; x += 8)
      for (int c = 0; c < 3; ++c) img.at(x, y)[c] = x < 48 ? 200.0f + x : 40.0f + x;
  SectorMaps s;
  s.cameras = {0};
  s.owner.emplace_back(96, 32, 1, std::uint8_t(0));
  StereoParams p;
  p.max_features = 8;
  const auto strongest = pick_interest_points({img}, s, p, 5);
  ASSERT_EQ(strongest.size(), 8u);
  for (const auto& pt : strongest) EXPECT_LT(pt.x, 48);
  p.spread_cell_px = 48;  // two cells: left and right halves
  const auto spread = pick_interest_points({img}, s, p, 5);
  ASSERT_EQ(spread.size(), 8u);
  int right = 0;
  for (const auto& pt : spread) right += pt.x >= 48;
  EXPECT_EQ(right, 4);
  EXPECT_LT(spread[0].x, 48);  // round one: the left cell's best (stronger), then the right's
  EXPECT_GE(spread[1].x, 48);
  EXPECT_EQ(spread[0].x, strongest[0].x);
  EXPECT_EQ(spread[0].y, strongest[0].y);
  p.spread_cell_px = -1;
  EXPECT_THROW(p.validate(), InputError);
}

}  // namespace
}  // namespace evg::mapper
