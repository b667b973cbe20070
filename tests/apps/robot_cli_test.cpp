// evgrid simulate with a scene whose robot collides along the traverse: exit 2, the scene, the
// segment and the object named, nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"

namespace {

TEST(RobotCli, ACollidingTraverseExitsTwoNamingTheSegmentAndTheObjectAndWritesNothing) {
  evg::test::TempDir tmp;
  const std::string scene = tmp.file("corridor.scene"), out = tmp.file("ds");
  std::ofstream(scene) << "name: corridor\n"
                          "rig: {baseline_m: 0.12, width: 64, height: 48}\n"
                          "traverse: {start: [0.5, 1.0], stops: 4, spacing_m: 1.0}\n"
                          "robot: {radius_m: 0.25, height_m: 0.8}\n"
                          "materials:\n"
                          "  - {name: grey, colour: [0.5, 0.5, 0.5]}\n"
                          "objects:\n"
                          "  - {type: floor, material: grey, min: [0, 0], max: [6, 2]}\n"
                          "  - {type: pillar, name: pillar, material: grey, position: [3, 1],"
                          " size: [0.3, 0.3]}\n";
  const evg::test::CliRun r =
      evg::test::run_cli(EVG_EVGRID, "simulate " + scene + " --out " + out + " --quick", tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(scene + ": 'robot': the robot (radius 0.25 m, height 0.8 m) hits "
                                  "'pillar'"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("between stop 2 (2.50, 1.00) and stop 3 (3.50, 1.00)"), std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
}

}  // namespace
