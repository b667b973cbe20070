// The shipped default hallway: loads, matches the Moravec report's data set, fits the grid.
#include <gtest/gtest.h>

#include "evg/sim/scene.hpp"
#include "evg/sim/scene_solids.hpp"
#include "evg/sim/truth.hpp"

namespace evg::sim {
namespace {

const std::string kHallway = std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene";

class Hallway : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new Scene(load_scene(kHallway)); }
  static void TearDownTestSuite() { delete scene_; }
  static Scene* scene_;
};
Scene* Hallway::scene_ = nullptr;

TEST_F(Hallway, ReproducesTheSeedDataSet) {
  const Scene& s = *scene_;
  EXPECT_EQ(s.traverse.stops, 25);
  EXPECT_DOUBLE_EQ(s.traverse.spacing_m, 0.4);
  EXPECT_EQ(s.traverse.headings, 4);
  EXPECT_NEAR(s.traverse.spacing_m * (s.traverse.stops - 1), 9.6, 1e-9);  // a 10 m traverse
  EXPECT_EQ(s.overhead.size(), 2u);
  EXPECT_EQ(s.rig.width, 640);
  EXPECT_EQ(s.rig.height, 480);
  EXPECT_NEAR(s.traverse.rig_height_m, 0.5, 0.1);
  EXPECT_GE(s.rig.baseline_m, 0.1);
  EXPECT_LE(s.rig.baseline_m, 0.15);
  EXPECT_GE(s.rig.hfov_rad, 60 * M_PI / 180);
  EXPECT_LE(s.rig.hfov_rad, 70 * M_PI / 180);
  EXPECT_EQ(s.grid.dims, CellIndex(512, 512, 128));
  EXPECT_DOUBLE_EQ(s.grid.cell_size, 0.02);
  EXPECT_FALSE(s.world.lights.empty());
}

TEST_F(Hallway, HasTheMaterialsThatMatterToStereo) {
  const World& w = scene_->world;
  std::set<Pattern> patterns;
  for (const auto& m : w.materials) patterns.insert(m.pattern);
  for (Pattern p :
       {Pattern::kCarpet, Pattern::kWoodGrain, Pattern::kPaint, Pattern::kLeaf, Pattern::kImage})
    EXPECT_EQ(patterns.count(p), 1u) << int(p);
  EXPECT_FALSE(w.textures.empty());  // the assimp path with a PNG texture is exercised
  int doors = 0, plants = 0;
  for (const auto& m : w.meshes) {
    doors += m.name.rfind("door", 0) == 0;
    plants += m.name.find("/leaves") != std::string::npos;
  }
  EXPECT_GE(doors, 4);
  EXPECT_GE(plants, 3);
}

TEST_F(Hallway, EverythingBelowTheCeilingFitsTheGrid) {
  const Scene& s = *scene_;
  const Vec3 lo = s.grid.origin, hi = s.grid.max_corner();
  EXPECT_NEAR(lo.z(), s.floor_z - 0.04, 1e-9);  // floor at the bottom: a slab of 2 cells
  EXPECT_GE(hi.z(), s.floor_z + 2.0);           // the eye band
  for (const auto& m : s.world.meshes) {
    for (const auto& v : m.vertices) {
      const Vec3 p = v.cast<double>();
      EXPECT_GE(p.x(), lo.x() - 1e-4) << m.name;
      EXPECT_GE(p.y(), lo.y() - 1e-4) << m.name;
      EXPECT_LE(p.x(), hi.x() + 1e-4) << m.name;
      EXPECT_LE(p.y(), hi.y() + 1e-4) << m.name;
      EXPECT_GE(p.z(), lo.z() - 1e-4) << m.name;
      // Walls and pillars reach the ceiling, which sits at or above the grid's top.
      if (m.name != "ceiling") {
        EXPECT_LE(p.z(), s.floor_z + 2.55 + 1e-4) << m.name;
      } else {
        EXPECT_GE(p.z(), hi.z() - 1e-4);
      }
    }
  }
}

TEST_F(Hallway, SolidsAreClosedAndOutward) {
  for (const auto& m : scene_->world.meshes) {
    EXPECT_TRUE(m.solid) << m.name;
    EXPECT_TRUE(is_closed(m)) << m.name;
    EXPECT_GT(signed_volume(m), 0.0) << m.name;
  }
}

TEST_F(Hallway, TraverseAndOverheadsStayInsideTheGrid) {
  const Scene& s = *scene_;
  const Vec3 dir(std::cos(s.traverse.direction_rad), std::sin(s.traverse.direction_rad), 0);
  for (int i = 0; i < s.traverse.stops; ++i) {
    const Vec3 p = s.traverse.start + dir * (i * s.traverse.spacing_m) +
                   Vec3(0, 0, s.floor_z + s.traverse.rig_height_m);
    EXPECT_TRUE(s.grid.contains(s.grid.cell_of(p))) << i;
  }
  for (const auto& T : s.overhead) {
    EXPECT_TRUE(s.grid.contains(s.grid.cell_of(T.translation())));
    EXPECT_LT((T.linear() * Vec3::UnitX()).z(), -0.3);  // looking down
  }
}

TEST_F(Hallway, QuickTruthHasTheRightCellsOccupied) {
  Scene s = load_scene(kHallway);
  make_quick(s);
  const TruthGrid truth = voxelize(s.world, s.grid);
  auto occupied = [&](double x, double y, double z) {
    const CellIndex c = s.grid.cell_of(Vec3(x, y, z));
    EXPECT_TRUE(s.grid.contains(c));
    return (truth.flags.at(c) & kTruthOccupied) != 0;
  };
  EXPECT_TRUE(occupied(5.0, 1.5, -0.02));  // carpet slab
  EXPECT_TRUE(occupied(0.05, 1.5, 1.0));   // near end wall
  EXPECT_TRUE(occupied(6.3, 6.05, 1.0));   // side room's back wall
  EXPECT_TRUE(occupied(6.3, 4.2, 1.0));    // pillar
  EXPECT_FALSE(occupied(2.0, 1.5, 0.5));   // the traverse at knee height
  EXPECT_FALSE(occupied(6.3, 3.4, 1.0));   // inside the side room
  EXPECT_FALSE(occupied(5.0, 8.0, 1.0));   // outside the building
  // The whole slab layer under the building is occupied.
  int slab = 0, cells = 0;
  for (double x = 0.1; x < 10.2; x += 0.08)
    for (double y = 0.5; y < 6.0; y += 0.08) ++cells, slab += occupied(x, y, -0.02);
  EXPECT_EQ(slab, cells);
}

TEST_F(Hallway, QuickIsSmall) {
  Scene s = load_scene(kHallway);
  make_quick(s);
  EXPECT_EQ(s.rig.width, 160);
  EXPECT_EQ(s.rig.height, 120);
  EXPECT_LE(s.traverse.stops, 4);
  EXPECT_LE(s.traverse.headings, 2);
  EXPECT_EQ(s.grid.dims, CellIndex(128, 128, 32));
  EXPECT_DOUBLE_EQ(s.grid.cell_size, 0.08);
  EXPECT_EQ(s.grid.origin, scene_->grid.origin);
  EXPECT_EQ(s.world.triangle_count(), scene_->world.triangle_count());
}

}  // namespace
}  // namespace evg::sim
