// Generated worlds end to end: the same seed gives the same bytes, the file loads as an ordinary
// scene, the robot's body passes its whole traverse, and the settled clutter rests on the floor.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "evg/core/error.hpp"
#include "evg/physics/robot_path.hpp"
#include "evg/sim/robot_check.hpp"
#include "evg/sim/scene.hpp"
#include "evg/sim/traverse.hpp"
#include "evg/test/temp_dir.hpp"
#include "evg/worldgen/generate.hpp"

namespace evg::worldgen {
namespace {

namespace fs = std::filesystem;

class GeneratedWorld_ : public ::testing::Test {
 protected:
  GeneratedWorld make(std::uint64_t seed, Style style, bool clutter = true) {
    GenerateOptions o;
    o.seed = seed;
    o.style = style;
    o.clutter = clutter;
    const std::string work = dir_.file("work" + std::to_string(runs_++));
    fs::create_directories(work);
    return generate_world(o, EVG_SCENE_ASSETS, work);
  }
  /// Writes the world beside a copy of the assets and loads it.
  sim::Scene load(const GeneratedWorld& w) {
    fs::create_directories(dir_.file("assets"));
    for (const std::string& f : w.asset_files)
      fs::copy_file(fs::path(EVG_SCENE_ASSETS) / f, dir_.file("assets/" + f),
                    fs::copy_options::overwrite_existing);
    std::ofstream(dir_.file("world.scene"), std::ios::binary) << w.scene_text;
    return sim::load_scene(dir_.file("world.scene"));
  }
  test::TempDir dir_;
  int runs_ = 0;
};

TEST_F(GeneratedWorld_, TheSameSeedGivesTheSameBytesAndAnotherSeedAnotherWorld) {
  const GeneratedWorld a = make(7, Style::kCorridor);
  const GeneratedWorld b = make(7, Style::kCorridor);
  EXPECT_EQ(a.scene_text, b.scene_text);
  EXPECT_NE(a.scene_text, make(8, Style::kCorridor).scene_text);
  EXPECT_NE(a.scene_text, make(7, Style::kLoop).scene_text);
}

TEST_F(GeneratedWorld_, EveryStyleLoadsWithRoomsLightsAndAPathThatFitsTheViewBudget) {
  for (const Style style : {Style::kCorridor, Style::kOffice, Style::kLoop}) {
    SCOPED_TRACE(style_name(style));
    const GeneratedWorld w = make(3, style);
    const sim::Scene s = load(w);
    EXPECT_EQ(s.traverse.kind, sim::TraverseParams::Kind::kWaypoints);
    EXPECT_LE(s.traverse.stops, 25);
    EXPECT_GE(s.traverse.stops, 10);
    EXPECT_EQ(s.traverse.stops, w.stops);
    EXPECT_EQ(s.overhead.size(), 2u);
    EXPECT_GE(w.rooms, style == Style::kCorridor ? 0 : 1);
    EXPECT_GE(s.world.lights.size(), 2u);
    EXPECT_GT(w.clutter, 0);
    // The grid covers the ceilings (issue 14: carving must see the ceiling).
    EXPECT_GT(s.grid.origin.z() + s.grid.dims.z() * s.grid.cell_size, 2.4);
    EXPECT_EQ(s.grid.dims.x() % 4, 0);
  }
}

TEST_F(GeneratedWorld_, TheRobotsBodyPassesEveryStopAndSegment) {
  for (const Style style : {Style::kCorridor, Style::kOffice, Style::kLoop}) {
    SCOPED_TRACE(style_name(style));
    const sim::Scene s = load(make(11, style));
    const std::vector<physics::StaticMesh> world = sim::static_meshes(s.world);
    std::vector<Vec3> stops;
    for (const Pose& T : sim::traverse_stops(s.traverse, s.floor_z))
      stops.emplace_back(T.translation().x(), T.translation().y(), s.floor_z);
    const auto hit = physics::first_path_collision(world, physics::RobotBody{}, stops);
    EXPECT_FALSE(hit) << "stop " << hit->stop << " hits " << hit->object;
    // And as evgrid simulate checks it, with the scene's own robot key.
    ASSERT_TRUE(s.robot.has_value());
    EXPECT_NO_THROW(sim::check_robot_traverse(s, sim::plan_views(s.traverse, s.floor_z, s.overhead)));
  }
}

TEST_F(GeneratedWorld_, SettledClutterRestsOnTheFloorNotInIt) {
  const GeneratedWorld w = make(5, Style::kOffice);
  EXPECT_LT(w.max_penetration_m, 0.002);
  const sim::Scene s = load(w);
  int clutter = 0;
  for (const sim::Mesh& m : s.world.meshes) {
    const std::string n = m.name;
    if (n.rfind("box_", 0) != 0 && n.rfind("chair_", 0) != 0 && n.rfind("bin_", 0) != 0 &&
        n.rfind("bench_", 0) != 0)
      continue;
    ++clutter;
    float lowest = 1e9f;
    for (const auto& v : m.vertices) lowest = std::min(lowest, v.z());
    EXPECT_GT(lowest, -0.002f) << n;  // none below the floor
    EXPECT_LT(lowest, 2.0f) << n;
  }
  EXPECT_GT(clutter, 0);
}

TEST_F(GeneratedWorld_, StructureOnlyHasNoClutterAndBadOptionsAreRefused) {
  const GeneratedWorld w = make(2, Style::kLoop, false);
  EXPECT_EQ(w.clutter, 0);
  EXPECT_EQ(w.scene_text.find("type: box"), std::string::npos);
  EXPECT_THROW((void)parse_style("castle"), InputError);
  GenerateOptions o;
  o.robot_radius_m = 0;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace evg::worldgen
