// The training camera (docs/scenes.md `training_camera`): one learning-only view per stop, its
// images and truth written like any camera's, its depth exact.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/image_io.hpp"
#include "evg/sim/scene.hpp"
#include "evg/sim/simulate.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::sim {
namespace {

// A bare floor: every ray of the training camera that points down meets the plane z = 0.
constexpr const char* kFloorScene = R"(
name: floor
materials:
  - {name: carpet, pattern: carpet}
lights:
  - {position: [2, 1.5, 2.4], intensity: 4}
objects:
  - {type: floor, material: carpet, min: [-4, -4], max: [8, 8]}
grid: {dims: [60, 40, 40], cell_size_m: 0.08, origin: [0, 0, -0.08]}
rig: {width: 160, height: 120}
traverse: {start: [0.5, 1.5], stops: 3, spacing_m: 0.4, headings: 2}
training_camera: {position: [0.1, 0, 0.9], pitch_deg: 40, width: 120, height: 90, hfov_deg: 80}
)";

TEST(TrainingCamera, ImagesEveryStopOnceAndItsDepthMeetsTheFloorWhereGeometrySaysIt) {
  std::istringstream text(kFloorScene);
  const Scene scene = load_scene_from(text, "memory/floor.scene");
  ASSERT_TRUE(scene.training_camera);
  test::TempDir tmp;
  const SimulateResult r = simulate(scene, {}, tmp.file("ds"));
  EXPECT_EQ(r.views, 3u * 2u + 3u);
  EXPECT_EQ(r.images, 3u * 2u * 6u + 3u);  // one plain image per training view
  const io::Dataset d = io::read_dataset(tmp.file("ds"));
  const io::DatasetTruth t = io::read_truth(tmp.file("ds"));
  ASSERT_EQ(d.training_rig.size(), 1u);
  const RigCamera& cam = d.training_rig.cameras[0];
  EXPECT_EQ(cam.model.width, 120);
  EXPECT_DOUBLE_EQ(cam.model.k1, 0.0);
  int training = 0;
  for (std::size_t v = 0; v < d.views.size(); ++v) {
    if (d.views[v].kind != io::ViewKind::kTraining) continue;
    const int stop = training++;
    EXPECT_EQ(d.views[v].stop, stop);
    EXPECT_TRUE(d.views[v].textured.empty());
    ASSERT_EQ(d.views[v].plain.size(), 1u);
    const ImageU8 plain = io::read_image_u8(d.path(d.views[v].plain[0]));
    EXPECT_EQ(plain.width, 120);
    const ImageF depth = io::read_image_f32(d.path(t.views[v].depth[0]));
    const Pose T_world_camera = t.views[v].T_world_rig * t.training_rig.cameras[0].T_rig_camera;
    // The mount: 0.9 m above the rig (0.5 m up), 0.1 m ahead, 40 degrees down.
    EXPECT_NEAR(T_world_camera.translation().z(), 1.4, 1e-9);
    int checked = 0;
    for (int y = 0; y < depth.height; y += 7)
      for (int x = 0; x < depth.width; x += 7) {
        const Vec3 d_cam = cam.model.ray(Vec2(x, y));  // unit length
        const Vec3 d_world = T_world_camera.linear() * d_cam;
        if (d_world.z() > -0.05) continue;  // near the horizon the floor's far edge may show
        // Distance along the ray to z = 0, times the ray's optical-axis part: the z-depth.
        const double expected = -T_world_camera.translation().z() / d_world.z() * d_cam.z();
        if (expected > 6.0) continue;
        EXPECT_NEAR(depth.at(x, y), expected, 2e-4 * expected) << "pixel " << x << ", " << y;
        ++checked;
      }
    EXPECT_GT(checked, 50);
  }
  EXPECT_EQ(training, 3);
}

TEST(TrainingCamera, BadMountValuesAreRefusedNamingTheKey) {
  std::string text = kFloorScene;
  text.replace(text.find("pitch_deg: 40"), 13, "pitch_deg: 120");
  std::istringstream in(text);
  try {
    (void)load_scene_from(in, "memory/floor.scene");
    FAIL() << "a pitch of 120 degrees was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("training_camera"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pitch"), std::string::npos) << e.what();
  }
  std::string unknown = kFloorScene;
  unknown.replace(unknown.find("width: 120"), 10, "widht: 120");
  std::istringstream in2(unknown);
  try {
    (void)load_scene_from(in2, "memory/floor.scene");
    FAIL() << "an unknown key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("widht"), std::string::npos) << e.what();
  }
}

// Without the key no training view is planned: the default hallway keeps its 102 views.
TEST(TrainingCamera, AbsentKeyPlansNoTrainingView) {
  std::string text = kFloorScene;
  text.erase(text.find("training_camera:"));
  std::istringstream in(text);
  const Scene scene = load_scene_from(in, "memory/floor.scene");
  EXPECT_FALSE(scene.training_camera);
  test::TempDir tmp;
  const SimulateResult r = simulate(scene, {}, tmp.file("ds"));
  EXPECT_EQ(r.views, 6u);
  EXPECT_EQ(io::read_dataset(tmp.file("ds")).training_rig.size(), 0u);
}

}  // namespace
}  // namespace evg::sim
