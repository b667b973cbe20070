// The robot's cylinder along a path in a corridor with a pillar: hits named, clear paths pass.
#include "evg/physics/robot_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "evg/core/error.hpp"
#include "physics_scenes.hpp"

namespace evg::physics {
namespace {

using testing::box_mesh;

/// A corridor along +x, 2 m wide between walls whose inner faces are y = -1 and y = +1, with a
/// 0.3 m square pillar centred on (3, 0), all 2.5 m high, on a floor slab whose top is z = 0.
std::vector<StaticMesh> corridor() {
  return {testing::floor_slab(), box_mesh("wall_right", Vec3(-1, -1.1, 0), Vec3(8, -1, 2.5)),
          box_mesh("wall_left", Vec3(-1, 1, 0), Vec3(8, 1.1, 2.5)),
          box_mesh("pillar", Vec3(2.85, -0.15, 0), Vec3(3.15, 0.15, 2.5))};
}

const RobotBody kRobot{0.25, 0.8, 0.02};

TEST(RobotPath, APathAroundThePillarPasses) {
  const std::vector<Vec3> stops = {{0, 0, 0},     {2, 0, 0}, {2.5, 0.6, 0},
                                   {3.5, 0.6, 0}, {4, 0, 0}, {5, 0, 0}};
  EXPECT_FALSE(first_path_collision(corridor(), kRobot, stops).has_value());
}

TEST(RobotPath, APathThroughThePillarIsRefusedOnTheSegmentThatReachesIt) {
  const std::vector<Vec3> stops = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}};
  const auto hit = first_path_collision(corridor(), kRobot, stops);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->stop, 2);
  EXPECT_EQ(hit->to_stop, 3);
  EXPECT_EQ(hit->object, "pillar");
  // The robot's front (x + 0.25) first passes the pillar's face x = 2.85 within one 2 cm step.
  EXPECT_NEAR(hit->point_world.x(), 2.85, 0.003);
  EXPECT_LE(std::abs(hit->point_world.y()), 0.15 + 1e-6);
  EXPECT_GT(hit->depth_m, 0.0);
  EXPECT_LT(hit->depth_m, 0.021);
}

TEST(RobotPath, AStopInsideThePillarIsNamedAsTheStop) {
  const auto hit = first_path_collision(corridor(), kRobot, {{3, 0.2, 0}, {4.5, 0, 0}});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->stop, 0);
  EXPECT_EQ(hit->to_stop, -1);
  EXPECT_EQ(hit->object, "pillar");
}

TEST(RobotPath, ASegmentBetweenTwoClearStopsThatCrossesThePillarIsCaught) {
  const std::vector<Vec3> a = {{2, 0, 0}}, b = {{4, 0, 0}};
  EXPECT_FALSE(first_path_collision(corridor(), kRobot, a).has_value());
  EXPECT_FALSE(first_path_collision(corridor(), kRobot, b).has_value());
  const auto hit = first_path_collision(corridor(), kRobot, {a[0], b[0]});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->stop, 0);
  EXPECT_EQ(hit->to_stop, 1);
  EXPECT_EQ(hit->object, "pillar");
}

TEST(RobotPath, TheRobotsRadiusDecidesWhetherItFitsBesideAWall) {
  // Centre 0.7 m from the wall at y = 1: a 0.69 m robot passes, a 0.71 m one scrapes it.
  const std::vector<Vec3> stops = {{4, 0.3, 0}, {6, 0.3, 0}};
  EXPECT_FALSE(first_path_collision(corridor(), RobotBody{0.69, 0.8, 0.02}, stops).has_value());
  const auto hit = first_path_collision(corridor(), RobotBody{0.71, 0.8, 0.02}, stops);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->stop, 0);
  EXPECT_EQ(hit->to_stop, -1);
  EXPECT_EQ(hit->object, "wall_left");
  EXPECT_NEAR(hit->point_world.y(), 1.0, 1e-3);
}

TEST(RobotPath, TheFloorIsNoObstacleButThingsAboveTheClearanceAndBelowTheTopAre) {
  std::vector<StaticMesh> world = corridor();
  world.push_back(box_mesh("mat", Vec3(5, -0.5, 0), Vec3(6, 0.5, 0.01)));  // 1 cm high
  const std::vector<Vec3> stops = {{4.5, 0, 0}, {6.5, 0, 0}};
  EXPECT_FALSE(first_path_collision(world, kRobot, stops).has_value());
  const auto low = first_path_collision(world, RobotBody{0.25, 0.8, 0.005}, stops);
  ASSERT_TRUE(low.has_value());
  EXPECT_EQ(low->object, "mat");
  // A thin open shelf (no thickness): above the robot's top it passes, below it is hit.
  world.pop_back();
  world.push_back(testing::quad_mesh("shelf", Vec3(5, -0.5, 0.85), Vec3(1, 0, 0), Vec3(0, 1, 0)));
  EXPECT_FALSE(first_path_collision(world, kRobot, stops).has_value());
  world.back() = testing::quad_mesh("shelf", Vec3(5, -0.5, 0.7), Vec3(1, 0, 0), Vec3(0, 1, 0));
  const auto shelf = first_path_collision(world, kRobot, stops);
  ASSERT_TRUE(shelf.has_value());
  EXPECT_EQ(shelf->object, "shelf");
  EXPECT_EQ(shelf->to_stop, 1);
}

TEST(RobotPath, AThinDoorAcrossTheCorridorIsCaughtOnTheSegment) {
  std::vector<StaticMesh> world = corridor();
  world.push_back(testing::quad_mesh("door", Vec3(5.5, -1, 0), Vec3(0, 2, 0), Vec3(0, 0, 2)));
  const auto hit = first_path_collision(world, kRobot, {{4.5, 0, 0}, {6.5, 0, 0}});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->object, "door");
  EXPECT_EQ(hit->to_stop, 1);
  EXPECT_NEAR(hit->point_world.x(), 5.5, 1e-3);
}

TEST(RobotPath, BadRobotsStopsAndStepsAreRefused) {
  const std::vector<Vec3> stops = {{0, 0, 0}};
  const auto key_of = [&](const RobotBody& r, const std::vector<Vec3>& s, double step) {
    try {
      (void)first_path_collision(corridor(), r, s, step);
    } catch (const InputError& e) {
      return e.key();
    }
    return std::string("no error");
  };
  EXPECT_EQ(key_of(RobotBody{0.0, 0.8, 0.02}, stops, 0.02), "radius_m");
  EXPECT_EQ(key_of(RobotBody{0.25, 0.02, 0.02}, stops, 0.02), "height_m");
  EXPECT_EQ(key_of(RobotBody{0.25, 0.8, -0.1}, stops, 0.02), "clearance_m");
  EXPECT_EQ(key_of(kRobot, stops, 0.0), "step_m");
  EXPECT_EQ(key_of(kRobot, {{0, 0, 0}, {1, std::numeric_limits<double>::quiet_NaN(), 0}}, 0.02),
            "stops[1]");
}

}  // namespace
}  // namespace evg::physics
