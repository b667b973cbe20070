// A scene's robot: parsed with its errors, and a traverse that its body collides along refused
// before anything is rendered, naming the scene, the stop or segment and the object.
#include "evg/sim/robot_check.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "evg/core/error.hpp"
#include "evg/sim/scene.hpp"
#include "evg/sim/simulate.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::sim {
namespace {

/// A corridor along x (inner faces y = 0.1 and 1.9) with a 0.3 m pillar centred on (3, 1);
/// `traverse` and `extra` (top-level keys) complete it.
std::string corridor(const std::string& traverse, const std::string& extra) {
  return "name: corridor\n"
         "rig: {baseline_m: 0.12, width: 64, height: 48}\n"
         "grid: {dims: [64, 32, 16], cell_size_m: 0.1, origin: [0, 0, -0.1]}\n"
         "traverse: " +
         traverse + "\n" + extra +
         "materials:\n"
         "  - {name: grey, colour: [0.5, 0.5, 0.5]}\n"
         "objects:\n"
         "  - {type: floor, name: floor, material: grey, min: [0, 0], max: [6, 2]}\n"
         "  - {type: wall, name: walls, material: grey, points: [[0, 0.05], [6, 0.05]]}\n"
         "  - {type: wall, name: far, material: grey, points: [[0, 1.95], [6, 1.95]]}\n"
         "  - {type: pillar, name: pillar, material: grey, position: [3, 1], size: [0.3, 0.3]}\n";
}

const std::string kRobot = "robot: {radius_m: 0.25, height_m: 0.8}\n";

class RobotCheck : public ::testing::Test {
 protected:
  Scene load(const std::string& text) {
    const std::string path = dir_.file("corridor.scene");
    std::ofstream(path) << text;
    return load_scene(path);
  }
  /// The message of the InputError that checking the scene's traverse throws ("" if none).
  std::string refusal(const Scene& scene) {
    try {
      check_robot_traverse(scene, plan_views(scene.traverse, scene.floor_z, scene.overhead));
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), scene.path);
      EXPECT_EQ(e.key(), "robot");
      return e.what();
    }
    return "";
  }
  test::TempDir dir_;
};

TEST_F(RobotCheck, TheRobotKeyIsReadWithItsDefaultsAndAbsentMeansNone) {
  const Scene with = load(corridor("{start: [0.5, 1.6], stops: 4, spacing_m: 1.0}",
                                   "robot: {radius_m: 0.3, height_m: 1.1, clearance_m: 0.05}\n"));
  ASSERT_TRUE(with.robot.has_value());
  EXPECT_EQ(with.robot->radius_m, 0.3);
  EXPECT_EQ(with.robot->height_m, 1.1);
  EXPECT_EQ(with.robot->clearance_m, 0.05);
  const Scene plain = load(corridor("{start: [0.5, 1.6], stops: 4, spacing_m: 1.0}", kRobot));
  EXPECT_EQ(plain.robot->clearance_m, 0.02);
  EXPECT_FALSE(load(corridor("{stops: 2}", "")).robot.has_value());
}

TEST_F(RobotCheck, BadRobotKeysAreRefusedAtTheirLine) {
  const auto error_of = [&](const std::string& robot) {
    try {
      (void)load(corridor("{stops: 2}", robot));
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 5) << e.what();  // the robot line of the file
      return e.key() + ": " + e.what();
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("robot: {radius_m: 0.25}\n").find("robot.height_m"), std::string::npos);
  EXPECT_NE(error_of("robot: {height_m: 0.8}\n").find("required key is missing"),
            std::string::npos);
  EXPECT_NE(error_of("robot: {radius_m: -0.2, height_m: 0.8}\n").find("must be positive"),
            std::string::npos);
  EXPECT_NE(
      error_of("robot: {radius_m: 0.2, height_m: 0.8, clearance_m: 0.9}\n").find("robot.height_m"),
      std::string::npos);
  EXPECT_NE(error_of("robot: {radius_m: 0.2, height_m: 0.8, colour: red}\n").find("colour"),
            std::string::npos);
}

TEST_F(RobotCheck, ATraverseBesideThePillarPasses) {
  EXPECT_EQ(refusal(load(corridor("{start: [0.5, 1.6], stops: 5, spacing_m: 1.0}", kRobot))), "");
}

TEST_F(RobotCheck, ASegmentThroughThePillarIsRefusedNamingBothStopsAndThePillar) {
  // Stops at x = 0.5, 1.5, 2.5, 3.5: each clear, the way from 2.5 to 3.5 through the pillar.
  const Scene scene = load(corridor("{start: [0.5, 1.0], stops: 4, spacing_m: 1.0}", kRobot));
  const std::string message = refusal(scene);
  EXPECT_NE(message.find(scene.path + ": 'robot': the robot (radius 0.25 m, height 0.8 m) hits "
                                      "'pillar' at (2.85,"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("between stop 2 (2.50, 1.00) and stop 3 (3.50, 1.00) of the traverse"),
            std::string::npos)
      << message;
}

TEST_F(RobotCheck, AStopInsideThePillarIsNamedWithItsPosition) {
  const std::string message =
      refusal(load(corridor("{start: [3.0, 1.1], stops: 2, spacing_m: 1.0}", kRobot)));
  EXPECT_NE(message.find("hits 'pillar'"), std::string::npos) << message;
  EXPECT_NE(message.find("at stop 0 (3.00, 1.10) of the traverse"), std::string::npos) << message;
}

TEST_F(RobotCheck, OverheadViewsAreNotRobotStopsAndTheFloorIsNoObstacle) {
  // An overhead triplet right above the pillar: no robot stands there.
  EXPECT_EQ(refusal(load(corridor("{start: [0.5, 1.6], stops: 3, spacing_m: 1.0}",
                                  kRobot + "overhead:\n  - {position: [3.0, 1.0, 2.0]}\n"))),
            "");
  const Scene scene = load(corridor("{start: [0.5, 1.6], stops: 3, spacing_m: 1.0}",
                                    kRobot + "overhead:\n  - {position: [3.0, 1.0, 2.0]}\n"));
  const auto stops =
      robot_stops(plan_views(scene.traverse, scene.floor_z, scene.overhead), scene.floor_z);
  ASSERT_EQ(stops.size(), 3u);
  EXPECT_TRUE(stops[2].isApprox(Vec3(2.5, 1.6, 0.0)));
}

TEST_F(RobotCheck, SimulateRefusesACollidingTraverseBeforeWritingAnything) {
  const Scene scene = load(corridor("{start: [0.5, 1.0], stops: 4, spacing_m: 1.0}", kRobot));
  const std::string out = dir_.file("run");
  EXPECT_THROW((void)simulate(scene, SimulateOptions{}, out), InputError);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
}

TEST_F(RobotCheck, TheHallwaysRobotPassesItsTraverse) {
  const Scene hallway = load_scene(EVG_SOURCE_DIR "/scenes/hallway.scene");
  ASSERT_TRUE(hallway.robot.has_value());
  EXPECT_NO_THROW(check_robot_traverse(
      hallway, plan_views(hallway.traverse, hallway.floor_z, hallway.overhead)));
}

}  // namespace
}  // namespace evg::sim
