// Bad scene files: every error is an InputError naming the file, the line and the key.
#include <gtest/gtest.h>

#include <fstream>

#include "evg/core/error.hpp"
#include "evg/sim/scene.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::sim {
namespace {

// Line numbers below are 1-based lines of this text (after the edit a test makes).
const std::string kBase =
    "name: base\n"                                                            // 1
    "rig: {baseline_m: 0.12, width: 64, height: 48}\n"                        // 2
    "traverse: {stops: 3}\n"                                                  // 3
    "materials:\n"                                                            // 4
    "  - {name: grey, colour: [0.5, 0.5, 0.5]}\n"                             // 5
    "objects:\n"                                                              // 6
    "  - {type: floor, material: grey, min: [0, 0], max: [4, 3]}\n"           // 7
    "  - {type: wall, name: w, material: grey, points: [[0, 0], [4, 0]]}\n";  // 8

struct Expected {
  int line;
  std::string key;
};

class SceneErrors : public ::testing::Test {
 protected:
  /// Writes `text`, loads it and checks the error's file, line and key.
  void expect_error(const std::string& text, const Expected& e) {
    const std::string path = dir_.file("bad.scene");
    std::ofstream(path) << text;
    try {
      (void)load_scene(path);
      ADD_FAILURE() << "no error for:\n" << text;
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), path) << error.what();
      EXPECT_EQ(error.line(), e.line) << error.what();
      EXPECT_EQ(error.key(), e.key) << error.what();
      EXPECT_NE(std::string(error.what()).find(path + ":" + std::to_string(e.line)),
                std::string::npos)
          << error.what();
    }
  }
  static std::string replace(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  }
  test::TempDir dir_;
};

TEST_F(SceneErrors, TheBaseSceneLoads) {
  const std::string path = dir_.file("ok.scene");
  std::ofstream(path) << kBase;
  EXPECT_EQ(load_scene(path).world.meshes.size(), 2u);
}

TEST_F(SceneErrors, UnknownKeys) {
  expect_error(kBase + "colour_depth: 8\n", {9, "colour_depth"});
  expect_error(replace(kBase, "width: 64", "widht: 64"), {2, "rig.widht"});
  expect_error(replace(kBase, "max: [4, 3]}", "max: [4, 3], heigth_m: 2}"),
               {7, "objects[0].heigth_m"});
  expect_error(replace(kBase, "{stops: 3}", "{stops: 3, speed: 1}"), {3, "traverse.speed"});
}

TEST_F(SceneErrors, BadValues) {
  expect_error(replace(kBase, "baseline_m: 0.12", "baseline_m: wide"), {2, "rig.baseline_m"});
  expect_error(replace(kBase, "baseline_m: 0.12", "baseline_m: 5"), {2, "rig.baseline_m"});
  expect_error(replace(kBase, "{stops: 3}", "{stops: 0}"), {3, "traverse.stops"});
  expect_error(replace(kBase, "[0.5, 0.5, 0.5]", "[0.5, 0.5]"), {5, "materials[0].colour"});
  expect_error(replace(kBase, "[0.5, 0.5, 0.5]", "[0.5, 0.5, 2]"), {5, "materials[0].colour"});
  expect_error(replace(kBase, "max: [4, 3]}", "max: [4, 3], thickness_m: -1}"),
               {7, "objects[0].thickness_m"});
  expect_error(replace(kBase, "type: floor", "type: sofa"), {7, "objects[0].type"});
  expect_error(replace(kBase, "floor, material: grey", "floor, material: gray"),
               {7, "objects[0].material"});
  expect_error(replace(kBase, "{name: grey,", "{name: grey, pattern: marble,"),
               {5, "materials[0].pattern"});
  expect_error(replace(kBase, "[[0, 0], [4, 0]]", "[[0, 0], [0, 0]]"), {8, "objects[1].points"});
  expect_error(kBase + "grid: {dims: [10, 10, 2.5]}\n", {9, "grid.dims"});
  expect_error(kBase + "grid: {cell_size_m: 0}\n", {9, "grid.cell_size_m"});
  expect_error(kBase + "grid:\n  dims: [5000, 10, 10]\n", {10, "grid.dims"});  // validate()
  expect_error(kBase + "projector: {hfov_deg: 200}\n", {9, "projector.hfov_deg"});
  expect_error(kBase + "ambient: 3\n", {9, "ambient"});
}

TEST_F(SceneErrors, DoorsMustSitOnAKnownWallSegment) {
  expect_error(kBase + "  - {type: door, material: grey, wall: v, at_m: 1}\n",
               {9, "objects[2].wall"});
  expect_error(kBase + "  - {type: door, material: grey, wall: w, at_m: 3.9}\n",
               {9, "objects[2].at_m"});
  expect_error(kBase + "  - {type: door, material: grey, wall: w, segment: 1, at_m: 1}\n",
               {9, "objects[2].segment"});
}

TEST_F(SceneErrors, MissingFiles) {
  expect_error(kBase + "  - {type: mesh, file: assets/none.obj, position: [1, 1]}\n",
               {9, "objects[2].file"});
  expect_error(
      replace(kBase, "{name: grey, colour: [0.5, 0.5, 0.5]}", "{name: grey, texture: none.png}"),
      {5, "materials[0].texture"});
}

TEST_F(SceneErrors, UnreadableModel) {
  std::ofstream(dir_.file("junk.ply")) << "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n";
  expect_error(kBase + "  - {type: mesh, file: junk.ply, position: [1, 1]}\n",
               {9, "objects[2].file"});
}

TEST_F(SceneErrors, MissingRequiredKeysAndDuplicates) {
  expect_error(replace(kBase, "min: [0, 0], ", ""), {7, "objects[0].min"});
  expect_error("name: x\nmaterials: [{name: g}]\n", {1, "objects"});
  expect_error(replace(kBase, "  - {name: grey, colour: [0.5, 0.5, 0.5]}\n",
                       "  - {name: grey}\n  - {name: grey}\n"),
               {6, "materials[1].name"});
  expect_error(replace(kBase, "{type: floor,", "{type: floor, name: w,"), {8, "objects[1].name"});
}

TEST_F(SceneErrors, RepeatedAndNonScalarKeys) {
  expect_error(kBase + "name: again\n", {9, "name"});
  expect_error(kBase + "[a, b]: 1\n", {9, ""});
}

TEST_F(SceneErrors, SyntaxErrorNamesTheLine) {
  expect_error(replace(kBase, "traverse: {stops: 3}", "traverse: {stops: 3"), {4, ""});
}

TEST_F(SceneErrors, MissingSceneFileIsAnIoError) {
  EXPECT_THROW((void)load_scene(dir_.file("absent.scene")), IoError);
}

}  // namespace
}  // namespace evg::sim
