// Scene files: each solid type and parameter section round-trips through the parser.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "evg/sim/scene.hpp"
#include "evg/sim/scene_solids.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::sim {
namespace {

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

const Mesh& mesh_named(const Scene& s, const std::string& name) {
  for (const auto& m : s.world.meshes)
    if (m.name == name) return m;
  throw std::runtime_error("no mesh " + name);
}

Eigen::AlignedBox3d bounds(const Mesh& m) {
  Eigen::AlignedBox3d box;
  for (const auto& v : m.vertices) box.extend(v.cast<double>());
  return box;
}

const char* kSolids = R"(name: solids
floor_z: 0.5
materials:
  - {name: grey, colour: [0.5, 0.5, 0.5]}
  - {name: wood, pattern: wood}
  - {name: leaf, pattern: leaf}
objects:
  - {type: floor, name: f, material: grey, min: [0, 0], max: [4, 3], thickness_m: 0.04}
  - {type: ceiling, name: c, material: grey, min: [0, 0], max: [4, 3], height_m: 2.5}
  - {type: wall, name: w, material: grey, points: [[0, 0], [4, 0], [4, 3]], thickness_m: 0.2, height_m: 2.5}
  - {type: door, name: d, material: wood, wall: w, segment: 1, at_m: 1.5, side: left}
  - {type: box, name: b, material: grey, position: [1, 1], size: [0.4, 0.6, 0.8], base_m: 0.1}
  - {type: pillar, name: p4, material: grey, position: [2, 2], size: [0.3, 0.3], height_m: 2}
  - {type: pillar, name: p8, material: grey, position: [3, 2], sides: 8, radius_m: 0.2, height_m: 2}
  - {type: plant, name: pl, position: [1, 2], pot_material: grey, leaf_material: leaf, leaves: 10}
)";

TEST(SceneParser, EverySolidTypeBecomesClosedMeshes) {
  test::TempDir dir;
  const Scene s = load_scene(write(dir.file("s.scene"), kSolids));
  EXPECT_EQ(s.name, "solids");
  EXPECT_EQ(s.world.materials.size(), 3u);
  const auto floor = bounds(mesh_named(s, "f"));
  EXPECT_NEAR(floor.max().z(), 0.5, 1e-6);  // top of the slab at floor_z
  EXPECT_NEAR(floor.min().z(), 0.46, 1e-6);
  EXPECT_NEAR(bounds(mesh_named(s, "c")).min().z(), 3.0, 1e-6);
  EXPECT_EQ(mesh_named(s, "w/0").triangles.size(), 12u);
  EXPECT_EQ(mesh_named(s, "w/1").triangles.size(), 12u);
  const auto door = bounds(mesh_named(s, "d"));  // on the x = 4 segment, left face (x < 4)
  EXPECT_NEAR(door.max().x(), 3.9, 1e-6);
  EXPECT_NEAR(door.min().x(), 3.87, 1e-6);
  EXPECT_NEAR(door.center().y(), 1.5, 1e-6);
  EXPECT_NEAR(door.min().z(), 0.5, 1e-6);
  const auto box = bounds(mesh_named(s, "b"));
  EXPECT_TRUE(box.min().isApprox(Vec3(0.8, 0.7, 0.6), 1e-6));
  EXPECT_TRUE(box.max().isApprox(Vec3(1.2, 1.3, 1.4), 1e-6));
  EXPECT_EQ(mesh_named(s, "p4").triangles.size(), 12u);
  EXPECT_EQ(mesh_named(s, "p8").triangles.size(), 28u);
  EXPECT_EQ(mesh_named(s, "pl/leaves").triangles.size(), 120u);
  EXPECT_EQ(mesh_named(s, "pl/leaves").material, s.world.material_index("leaf"));
  EXPECT_EQ(mesh_named(s, "d").material, s.world.material_index("wood"));
  for (const auto& m : s.world.meshes) {
    EXPECT_TRUE(m.solid && is_closed(m)) << m.name;
    EXPECT_GT(signed_volume(m), 0.0) << m.name;
  }
}

// Instances: one per scene object, in file order; a wall's segments and a plant's three
// meshes are one object each.
TEST(SceneParser, EachSceneObjectIsOneInstanceWhateverItsMeshes) {
  test::TempDir dir;
  const Scene s = load_scene(write(dir.file("s.scene"), kSolids));
  EXPECT_EQ(s.world.objects, (std::vector<std::string>{"f", "c", "w", "d", "b", "p4", "p8", "pl"}));
  auto object_of = [&](const std::string& mesh) {
    return s.world.objects.at(std::size_t(mesh_named(s, mesh).object));
  };
  EXPECT_EQ(object_of("w/0"), "w");
  EXPECT_EQ(object_of("w/1"), "w");
  EXPECT_EQ(object_of("d"), "d");
  for (const char* part : {"pl/pot", "pl/stem", "pl/leaves"}) EXPECT_EQ(object_of(part), "pl");
  for (const auto& m : s.world.meshes) EXPECT_GE(m.object, 0) << m.name;
}

TEST(SceneParser, RunParametersRoundTrip) {
  test::TempDir dir;
  const std::string text = R"(
grid: {dims: [64, 32, 16], cell_size_m: 0.05, origin: [1, 2, -0.1]}
rig: {baseline_m: 0.14, width: 320, height: 240, hfov_deg: 70, pitch_deg: 5}
projector: {enabled: false, position: [0.01, 0.02, -0.05], yaw_deg: 90, hfov_deg: 90, vfov_deg: 60, intensity: 2, pattern_px: 512, blob_px: 3, seed: 9}
traverse: {start: [1, 2], direction_deg: 90, stops: 5, spacing_m: 0.5, headings: 3, rig_height_m: 0.4}
overhead:
  - {position: [1, 1, 2], yaw_deg: 90, pitch_deg: 60}
imperfections: {enabled: false, noise: true, noise_sigma: 2}
ambient: 0.2
background: [0.1, 0.2, 0.3]
lights:
  - {position: [1, 2, 2.4], colour: [1, 0.9, 0.8], intensity: 5}
materials:
  - {name: grey}
objects: []
)";
  const Scene s = load_scene(write(dir.file("p.scene"), text));
  EXPECT_EQ(s.name, "p");  // from the file name
  EXPECT_EQ(s.grid.dims, CellIndex(64, 32, 16));
  EXPECT_DOUBLE_EQ(s.grid.cell_size, 0.05);
  EXPECT_EQ(s.grid.origin, Vec3(1, 2, -0.1));
  EXPECT_DOUBLE_EQ(s.rig.baseline_m, 0.14);
  EXPECT_EQ(s.rig.width, 320);
  EXPECT_NEAR(s.rig.hfov_rad, 70 * M_PI / 180, 1e-12);
  EXPECT_NEAR(s.rig.pitch_rad, 5 * M_PI / 180, 1e-12);
  EXPECT_FALSE(s.projector.enabled);
  EXPECT_TRUE(s.projector.T_rig_projector.translation().isApprox(Vec3(0.01, 0.02, -0.05)));
  // Optical z (forward) of a projector yawed 90 degrees points along the rig's +y.
  EXPECT_TRUE((s.projector.T_rig_projector.linear() * Vec3::UnitZ()).isApprox(Vec3::UnitY()));
  EXPECT_EQ(s.projector.pattern_px, 512);
  EXPECT_EQ(s.projector.seed, 9u);
  EXPECT_EQ(s.traverse.stops, 5);
  EXPECT_NEAR(s.traverse.direction_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(s.traverse.start.head<2>(), Vec2(1, 2));
  ASSERT_EQ(s.overhead.size(), 1u);
  EXPECT_NEAR((s.overhead[0].linear() * Vec3::UnitX()).z(), -std::sin(M_PI / 3), 1e-9);
  EXPECT_FALSE(s.imperfections.distortion);  // enabled: false switches all off...
  EXPECT_TRUE(s.imperfections.noise);        // ...then single ones back on
  EXPECT_DOUBLE_EQ(s.imperfections.noise_sigma, 2.0);
  EXPECT_DOUBLE_EQ(s.world.ambient, 0.2);
  EXPECT_EQ(s.world.background, Vec3(0.1, 0.2, 0.3));
  ASSERT_EQ(s.world.lights.size(), 1u);
  EXPECT_DOUBLE_EQ(s.world.lights[0].intensity, 5.0);
}

TEST(SceneParser, DefaultsWhenSectionsAreAbsent) {
  test::TempDir dir;
  const Scene s = load_scene(write(dir.file("d.scene"), "materials: [{name: g}]\nobjects: []\n"));
  EXPECT_EQ(s.grid, GridSpec());
  EXPECT_EQ(s.traverse.stops, TraverseParams().stops);
  EXPECT_TRUE(s.projector.enabled);
  // The default projector looks forward along the rig's x.
  EXPECT_TRUE((s.projector.T_rig_projector.linear() * Vec3::UnitZ()).isApprox(Vec3::UnitX()));
}

TEST(SceneParser, TexturesResolveAgainstTheSceneDirectory) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.file("sub/tex"));
  io::write_png(dir.file("sub/tex/t.png"), ImageU8(4, 2, 3, 128));
  const std::string path = write(dir.file("sub/t.scene"),
                                 "materials: [{name: poster, texture: tex/t.png}]\nobjects: []\n");
  const Scene s = load_scene(path);
  ASSERT_EQ(s.world.textures.size(), 1u);
  EXPECT_EQ(s.world.textures[0].width, 4);
  EXPECT_EQ(s.world.materials[0].pattern, Pattern::kImage);
  EXPECT_EQ(s.world.materials[0].texture, 0);
}

TEST(SceneParser, AStreamParsesAsTheFileAndResolvesFilesAgainstTheGivenPath) {
  // load_scene_from is what load_scene calls and what the scene fuzzer drives.
  test::TempDir dir;
  const Scene from_file = load_scene(write(dir.file("s.scene"), kSolids));
  std::istringstream text(kSolids);
  const Scene from_stream = load_scene_from(text, "memory/s.scene");
  EXPECT_EQ(from_stream.path, "memory/s.scene");
  ASSERT_EQ(from_stream.world.meshes.size(), from_file.world.meshes.size());
  for (std::size_t i = 0; i < from_file.world.meshes.size(); ++i) {
    EXPECT_EQ(from_stream.world.meshes[i].name, from_file.world.meshes[i].name);
    EXPECT_EQ(from_stream.world.meshes[i].vertices, from_file.world.meshes[i].vertices);
  }
  std::filesystem::create_directories(dir.file("sub/tex"));
  io::write_png(dir.file("sub/tex/t.png"), ImageU8(4, 2, 3, 128));
  const std::string poster = "materials: [{name: poster, texture: tex/t.png}]\nobjects: []\n";
  std::istringstream in_sub(poster);
  EXPECT_EQ(load_scene_from(in_sub, dir.file("sub/t.scene")).world.textures.size(), 1u);
  std::istringstream elsewhere(poster);
  try {
    (void)load_scene_from(elsewhere, dir.file("t.scene"));
    ADD_FAILURE() << "a texture beside no scene was found";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("t.scene"));
    EXPECT_NE(std::string(e.what()).find("file not found"), std::string::npos) << e.what();
  }
}

TEST(SceneParser, TheExampleInTheDocsLoads) {
  std::ifstream in(std::string(EVG_SOURCE_DIR) + "/docs/scenes.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto begin = doc.find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const auto end = doc.find("```", begin + 8);
  test::TempDir dir;
  const Scene s = load_scene(write(dir.file("room.scene"), doc.substr(begin + 8, end - begin - 8)));
  EXPECT_EQ(s.name, "room");
  EXPECT_EQ(s.world.meshes.size(), 6u);  // floor, 4 wall segments, door
  EXPECT_EQ(s.traverse.stops, 8);
}

TEST(SceneParser, PatternDefaultsLookRight) {
  test::TempDir dir;
  const Scene s = load_scene(
      write(dir.file("m.scene"),
            "materials: [{name: c, pattern: carpet}, {name: l, pattern: leaf}, {name: w, pattern: "
            "wood}]\nobjects: []\n"));
  EXPECT_LT(s.world.materials[0].scale_m, 0.01);   // millimetre speckle
  EXPECT_LT(s.world.materials[1].underside, 0.5);  // leaves dark below
  EXPECT_LT(s.world.materials[2].contrast, 0.5);   // low-contrast grain
}

}  // namespace
}  // namespace evg::sim
