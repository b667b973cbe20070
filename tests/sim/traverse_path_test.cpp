// Any path: stops spaced along a polyline of waypoints (turns included), or one stop per line
// of a poses file; both through the scene parser with errors naming file, line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "evg/core/error.hpp"
#include "evg/io/trajectory_io.hpp"
#include "evg/sim/traverse.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::sim {
namespace {

TEST(StopsAlong, AnLShapedPathPutsStopsEverySpacingByArcLengthThroughTheCorner) {
  // 1 m east, then 1 m north; 0.3 m apart: arc lengths 0, 0.3, ..., 1.8.
  const auto stops = stops_along({{0, 0}, {1, 0}, {1, 1}}, 0.3);
  ASSERT_EQ(stops.size(), 7u);
  EXPECT_LT((stops[3].position - Vec2(0.9, 0)).norm(), 1e-12);
  EXPECT_NEAR(stops[3].yaw_rad, 0.0, 1e-12);
  EXPECT_LT((stops[4].position - Vec2(1.0, 0.2)).norm(), 1e-12);  // 0.1 m past the corner
  EXPECT_NEAR(stops[4].yaw_rad, kPi / 2, 1e-12);
  EXPECT_LT((stops[6].position - Vec2(1.0, 0.8)).norm(), 1e-12);
}

TEST(StopsAlong, AStopLandingOnTheEndIsKeptAndOnAVertexTakesTheOutgoingSegment) {
  const auto stops = stops_along({{0, 0}, {0.5, 0}, {0.5, -0.5}}, 0.5);
  ASSERT_EQ(stops.size(), 3u);
  EXPECT_LT((stops[1].position - Vec2(0.5, 0)).norm(), 1e-12);
  EXPECT_NEAR(stops[1].yaw_rad, -kPi / 2, 1e-12);
  EXPECT_LT((stops[2].position - Vec2(0.5, -0.5)).norm(), 1e-12);
}

TEST(TraversePath, WaypointsFacingThePathTurnTheRigWithIt) {
  TraverseParams t;
  t.kind = TraverseParams::Kind::kWaypoints;
  t.facing = TraverseParams::Facing::kPath;
  t.waypoints = {{1, 1}, {2, 1}, {2, 3}};
  t.spacing_m = 0.5;
  t.stops = 7;
  t.headings = 2;
  t.rig_height_m = 0.4;
  const auto views = plan_views(t, 0.1, {});
  ASSERT_EQ(views.size(), 14u);
  const auto& after_turn = views[2 * 3];  // stop 3: 0.5 m up the second segment
  EXPECT_EQ(after_turn.stop, 3);
  EXPECT_LT((after_turn.T_world_rig.translation() - Vec3(2, 1.5, 0.5)).norm(), 1e-12);
  const Vec3 forward = after_turn.T_world_rig.linear() * Vec3::UnitX();
  EXPECT_LT((forward - Vec3(0, 1, 0)).norm(), 1e-12);
  // Its second heading looks back down the path.
  const Vec3 back = views[2 * 3 + 1].T_world_rig.linear() * Vec3::UnitX();
  EXPECT_LT((back - Vec3(0, -1, 0)).norm(), 1e-12);
  // Fixed facing: every stop looks along direction_rad.
  t.facing = TraverseParams::Facing::kFixed;
  t.direction_rad = kPi;
  const auto fixed = plan_views(t, 0.1, {});
  EXPECT_NEAR(std::abs(fixed[2 * 3].heading_rad), kPi, 1e-12);
  EXPECT_NEAR(fixed[2 * 3 + 1].heading_rad, 0.0, 1e-12);
}

TEST(TraversePath, MoreStopsThanTheWaypointsHoldIsRefused) {
  TraverseParams t;
  t.kind = TraverseParams::Kind::kWaypoints;
  t.waypoints = {{0, 0}, {1, 0}};
  t.spacing_m = 0.5;
  t.stops = 4;  // 0, 0.5, 1.0 fit
  try {
    t.validate();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "stops");
    EXPECT_NE(std::string(e.what()).find("only 3 stops"), std::string::npos) << e.what();
  }
}

TEST(TraversePath, PosesTakeEveryLineAsItsStopAndTurnAboutTheVertical) {
  TraverseParams t;
  t.kind = TraverseParams::Kind::kPoses;
  const Pose a = make_pose(Vec3(1, 2, 0.7), 0.3, 0.2, 0.1);
  const Pose b = make_pose(Vec3(3, 2, 0.9), -1.0);
  t.poses = {a, b};
  t.stops = 2;
  t.headings = 2;
  const auto views = plan_views(t, 5.0, {});  // floor_z does not move a given pose
  ASSERT_EQ(views.size(), 4u);
  EXPECT_TRUE(views[0].T_world_rig.isApprox(a, 1e-15));
  EXPECT_TRUE(views[2].T_world_rig.isApprox(b, 1e-15));
  const Pose turned = views[3].T_world_rig;
  EXPECT_LT((turned.translation() - b.translation()).norm(), 1e-15);
  EXPECT_NEAR(views[3].heading_rad, std::remainder(-1.0 + kPi, 2 * kPi), 1e-12);
  EXPECT_LT(((turned.linear() * Vec3::UnitX()) + (b.linear() * Vec3::UnitX())).norm(), 1e-12);
}

class TraverseScene : public ::testing::Test {
 protected:
  std::string scene(const std::string& traverse) {
    const std::string path = dir_.file("s.scene");
    std::ofstream(path) << "name: s\n"
                        << "traverse: " << traverse << "\n"
                        << "materials: [{name: grey}]\n"
                        << "objects: [{type: floor, material: grey, min: [0, 0], max: [4, 4]}]\n";
    return path;
  }
  /// The key (or, for an error inside the poses file, the line) the error names.
  void expect_error(const std::string& traverse, const std::string& key,
                    const std::string& words) {
    const std::string path = scene(traverse);
    try {
      (void)load_scene(path);
      ADD_FAILURE() << "no error for " << traverse;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
  test::TempDir dir_;
};

TEST_F(TraverseScene, WaypointsLoadWithTheStopsThatFit) {
  const Scene s = load_scene(scene("{waypoints: [[0.5, 0.5], [3.5, 0.5], [3.5, 3.5]], spacing_m: 1}"));
  EXPECT_EQ(s.traverse.kind, TraverseParams::Kind::kWaypoints);
  EXPECT_EQ(s.traverse.facing, TraverseParams::Facing::kPath);
  EXPECT_EQ(s.traverse.stops, 7);
  EXPECT_EQ(traverse_stops(s.traverse, 0.0).size(), 7u);
}

TEST_F(TraverseScene, PosesFileRoundTripsTheTrajectoryExportTrainingWrites) {
  const Pose a = make_pose(Vec3(1, 2, 0.5), 0.25, 0.1, -0.05);
  const Pose b = make_pose(Vec3(1.5, 2, 0.5), 1.25);
  std::ofstream(dir_.file("path.txt")) << "# timestamp tx ty tz qx qy qz qw\n"
                                       << io::tum_line(0, a) << "\n"
                                       << io::tum_line(1, b);
  const Scene s = load_scene(scene("{poses_file: path.txt}"));
  ASSERT_EQ(s.traverse.kind, TraverseParams::Kind::kPoses);
  EXPECT_EQ(s.traverse.stops, 2);
  EXPECT_EQ(s.traverse.headings, 1);
  const auto stops = traverse_stops(s.traverse, 0.0);
  EXPECT_TRUE(stops[0].isApprox(a, 1e-8));
  EXPECT_TRUE(stops[1].isApprox(b, 1e-8));
}

TEST_F(TraverseScene, SevenColumnPosesAreXyzThenWxyz) {
  std::ofstream(dir_.file("path.txt")) << "1 2 0.5 0.7071067811865476 0 0 0.7071067811865476\n";
  const Scene s = load_scene(scene("{poses_file: path.txt}"));
  const Vec3 forward = s.traverse.poses[0].linear() * Vec3::UnitX();
  EXPECT_LT((forward - Vec3(0, 1, 0)).norm(), 1e-12);  // 90 degrees about z
  EXPECT_LT((s.traverse.poses[0].translation() - Vec3(1, 2, 0.5)).norm(), 1e-15);
}

TEST_F(TraverseScene, BadPathsAreRefusedNamingTheKey) {
  expect_error("{waypoints: [[0, 0]]}", "traverse.waypoints", "at least two");
  expect_error("{waypoints: [[0, 0], [0, 0], [1, 1]]}", "traverse.waypoints", "coincide");
  expect_error("{waypoints: [[0, 0], [1, 0]], start: [0, 0]}", "traverse.start", "no meaning");
  expect_error("{waypoints: [[0, 0], [1, 0]], spacing_m: 0}", "traverse.spacing_m", "positive");
  expect_error("{waypoints: [[0, 0], [1, 0]], facing: sideways}", "traverse.facing", "sideways");
  expect_error("{waypoints: [[0, 0], [1, 0]], spacing_m: 0.5, stops: 9}", "traverse.stops",
               "only 3");
  expect_error("{facing: path}", "traverse.facing", "needs waypoints");
  expect_error("{poses_file: missing.txt}", "traverse.poses_file", "not found");
  std::ofstream(dir_.file("p.txt")) << "0 1 2 3 0 0 0 1\n";
  expect_error("{poses_file: p.txt, rig_height_m: 1}", "traverse.rig_height_m", "no meaning");
  expect_error("{poses_file: p.txt, waypoints: [[0, 0], [1, 0]]}", "traverse.poses_file",
               "not both");
}

TEST_F(TraverseScene, BadPosesFilesNameTheFileAndLine) {
  const auto expect_bad = [&](const std::string& text, int line, const std::string& words) {
    std::ofstream(dir_.file("p.txt")) << text;
    const std::string path = scene("{poses_file: p.txt}");
    try {
      (void)load_scene(path);
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir_.file("p.txt")) << e.what();
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expect_bad("# only a comment\n", 0, "no poses");
  expect_bad("0 1 2 3 0 0 0 1\n1 2 3 1 0 0 0\n", 2, "where earlier lines have 8");
  expect_bad("0 1 2 3 0 0\n", 1, "got 6");
  expect_bad("0 1 2 3 0 0 0 2\n", 1, "norm");
  expect_bad("\n\n0 1 x 3 0 0 0 1\n", 3, "'x' is not a number");
  expect_bad("0 1 nan 3 0 0 0 1\n", 1, "not finite");
}

}  // namespace
}  // namespace evg::sim
