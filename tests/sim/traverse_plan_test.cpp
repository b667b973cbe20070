#include <gtest/gtest.h>

#include <cmath>

#include "evg/core/error.hpp"
#include "evg/sim/pose_noise.hpp"
#include "evg/sim/traverse.hpp"

namespace evg::sim {
namespace {

TraverseParams seed_traverse() {
  TraverseParams t;
  t.start = Vec3(0.3, 1.0, 7.0);  // z must be ignored
  t.direction_rad = 0.0;
  t.stops = 25;
  t.spacing_m = 0.4;
  t.headings = 4;
  t.rig_height_m = 0.5;
  return t;
}

TEST(TraversePlan, SeedTraverseHas100GroundViewsAndTheOverheads) {
  const std::vector<Pose> overhead = {make_pose(Vec3(2, 1, 2.3), 0.5, 1.2),
                                      make_pose(Vec3(8, 1, 2.3), -2.0, 1.2)};
  const auto views = plan_views(seed_traverse(), 0.1, overhead);
  ASSERT_EQ(views.size(), 102u);
  EXPECT_EQ(views[0].id, "v000");
  EXPECT_EQ(views[99].id, "v099");
  EXPECT_EQ(views[101].id, "v101");
  EXPECT_EQ(views[100].kind, io::ViewKind::kOverhead);
  EXPECT_EQ(views[100].stop, -1);
  EXPECT_NEAR(views[100].heading_rad, 0.5, 1e-12);
  EXPECT_NEAR(views[101].heading_rad, -2.0, 1e-12);
  EXPECT_TRUE(views[101].T_world_rig.isApprox(overhead[1]));
}

// The training camera rides the rig: one view per stop, after every other view (so their ids
// stay), at the stop's first heading; reported with that view's pose, noise and all.
TEST(TraversePlan, TrainingViewsComeOnePerStopAtItsFirstHeadingAfterTheOthers) {
  std::vector<PlannedView> views = plan_views(seed_traverse(), 0.1, {make_pose(Vec3(2, 1, 2), 0)});
  add_training_views(views);
  ASSERT_EQ(views.size(), 101u + 25u);
  EXPECT_EQ(views[100].kind, io::ViewKind::kOverhead);
  for (int s = 0; s < 25; ++s) {
    const PlannedView& t = views[101 + s];
    EXPECT_EQ(t.kind, io::ViewKind::kTraining);
    EXPECT_EQ(t.id, view_id(101 + s));
    EXPECT_EQ(t.stop, s);
    EXPECT_TRUE(t.T_world_rig.isApprox(views[std::size_t(s) * 4].T_world_rig, 1e-15));
    EXPECT_DOUBLE_EQ(t.heading_rad, views[std::size_t(s) * 4].heading_rad);
  }
  io::PoseNoise noise;
  noise.jitter_m = 0.01;
  noise.drift_m_per_stop = 0.005;
  noise.stop_rad = 0.01;
  const std::vector<Pose> reported = reported_poses(views, noise, 7);
  ASSERT_EQ(reported.size(), views.size());
  for (int s = 0; s < 25; ++s) {
    EXPECT_TRUE(reported[101 + s].isApprox(reported[std::size_t(s) * 4], 1e-15)) << "stop " << s;
    EXPECT_FALSE(reported[101 + s].isApprox(views[101 + s].T_world_rig, 1e-6)) << "stop " << s;
  }
}

TEST(TraversePlan, StopsAreEvenlySpacedAlongTheDirectionAtRigHeight) {
  TraverseParams t = seed_traverse();
  t.direction_rad = kPi / 6;
  const auto views = plan_views(t, 0.1, {});
  const Vec3 along(std::cos(kPi / 6), std::sin(kPi / 6), 0);
  for (const auto& v : views) {
    EXPECT_EQ(v.kind, io::ViewKind::kGround);
    const Vec3 p = v.T_world_rig.translation();
    EXPECT_NEAR(p.z(), 0.6, 1e-12);
    const Vec3 expected = Vec3(0.3, 1.0, 0.6) + along * (0.4 * v.stop);
    EXPECT_LT((p - expected).norm(), 1e-12) << v.id;
  }
  // Consecutive stops are exactly one spacing apart.
  EXPECT_NEAR((views[4].T_world_rig.translation() - views[0].T_world_rig.translation()).norm(), 0.4,
              1e-12);
  EXPECT_EQ(views.back().stop, 24);
}

TEST(TraversePlan, HeadingsTurnByEqualStepsFromTheDirectionOfTravel) {
  TraverseParams t = seed_traverse();
  t.direction_rad = 0.3;
  const auto views = plan_views(t, 0.0, {});
  for (int h = 0; h < 4; ++h) {
    const auto& v = views[std::size_t(8 + h)];  // stop 2
    EXPECT_EQ(v.stop, 2);
    const double expected = std::remainder(0.3 + h * kPi / 2, 2 * kPi);
    EXPECT_NEAR(v.heading_rad, expected, 1e-12);
    // The rig's forward axis points along the heading, level.
    const Vec3 forward = v.T_world_rig.linear() * Vec3::UnitX();
    EXPECT_NEAR(forward.x(), std::cos(expected), 1e-12);
    EXPECT_NEAR(forward.y(), std::sin(expected), 1e-12);
    EXPECT_NEAR(forward.z(), 0.0, 1e-12);
    EXPECT_NEAR((v.T_world_rig.linear() * Vec3::UnitZ()).z(), 1.0, 1e-12);
  }
}

TEST(TraversePlan, ManyViewsKeepUniqueIds) {
  TraverseParams t = seed_traverse();
  t.stops = 300;
  const auto views = plan_views(t, 0.0, {});
  EXPECT_EQ(views[1000].id, "v1000");
  EXPECT_EQ(views[999].id, "v999");
}

TEST(TraversePlan, BadTraverseNamesTheKey) {
  TraverseParams t = seed_traverse();
  t.stops = 0;
  try {
    (void)plan_views(t, 0.0, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "stops");
  }
  t = seed_traverse();
  t.headings = -1;
  EXPECT_THROW((void)plan_views(t, 0.0, {}), InputError);
  t = seed_traverse();
  t.spacing_m = std::nan("");
  EXPECT_THROW((void)plan_views(t, 0.0, {}), InputError);
  t = seed_traverse();
  t.rig_height_m = 0.0;
  EXPECT_THROW((void)plan_views(t, 0.0, {}), InputError);
}

}  // namespace
}  // namespace evg::sim
