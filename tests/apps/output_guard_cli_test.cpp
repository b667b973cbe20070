// An output never overwrites an input (issue 16's "inputs destroyed, exit 0" cases): each
// command refuses, before it reads or writes anything, an output that is an input, lies inside
// an input folder or contains one; the input is left byte for byte.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"

namespace {
namespace fs = std::filesystem;

using evg::test::CliRun;
using evg::test::TempDir;

CliRun evgrid(const std::string& args, const TempDir& tmp) {
  return evg::test::run_cli(EVG_EVGRID, args, tmp);
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

/// Runs `args`, expects exit 2 naming `key`, and every listed file unchanged.
void expect_refused(const std::string& args, const std::string& key,
                    const std::vector<std::string>& kept, const TempDir& tmp) {
  std::vector<std::string> before;
  for (const auto& f : kept) before.push_back(read(f));
  const CliRun r = evgrid(args, tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(key), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("never overwrites an input"), std::string::npos) << r.output;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    ASSERT_TRUE(fs::exists(kept[i])) << kept[i] << " was deleted";
    EXPECT_EQ(read(kept[i]), before[i]) << kept[i] << " was changed";
  }
}

TEST(OutputGuard, ExportPlyOverItsGridIsRefused) {
  TempDir tmp;
  const std::string grid = tmp.file("m.evg");
  write(grid, "grid bytes");
  expect_refused("export " + grid + " --ply " + grid, "--ply", {grid}, tmp);
}

TEST(OutputGuard, ScoreJsonOverItsGridIsRefused) {
  TempDir tmp;
  const std::string grid = tmp.file("m.evg");
  write(grid, "grid bytes");
  expect_refused("score " + grid + " --truth " + tmp.file("q") + " --json " + grid, "--json",
                 {grid}, tmp);
}

TEST(OutputGuard, SimulateOverItsSceneIsRefused) {
  TempDir tmp;
  const std::string scene = tmp.file("s.scene");
  write(scene, "# a scene\n");
  expect_refused("simulate " + scene + " --out " + scene, "--out", {scene}, tmp);
}

TEST(OutputGuard, SimulateIntoTheSceneFolderIsRefusedAndDeletesNothing) {
  TempDir tmp;
  const std::string scene = tmp.file("scn/s.scene"), asset = tmp.file("scn/assets/a.png");
  const std::string unrelated = tmp.file("scn/notes.txt");
  write(scene, "# a scene\n");
  write(asset, "png");
  write(unrelated, "keep me");
  expect_refused("simulate " + scene + " --out " + tmp.file("scn"), "--out",
                 {scene, asset, unrelated}, tmp);
}

TEST(OutputGuard, StereoOverTheDataSetFileIsRefused) {
  TempDir tmp;
  const std::string json = tmp.file("q/dataset.json");
  write(json, "{}");
  expect_refused("stereo " + tmp.file("q") + " --out " + json, "--out", {json}, tmp);
}

TEST(OutputGuard, MapIntoTheTruthIsRefused) {
  TempDir tmp;
  const std::string truth = tmp.file("q/truth/occupancy.evg");
  write(truth, "truth bytes");
  write(tmp.file("q/dataset.json"), "{}");
  expect_refused("map " + tmp.file("q") + " --out " + truth, "--out", {truth}, tmp);
}

TEST(OutputGuard, CalibrateIntoTheDataSetIsRefused) {
  TempDir tmp;
  const std::string json = tmp.file("q/dataset.json");
  write(json, "{}");
  expect_refused("calibrate " + tmp.file("q") + " --out " + tmp.file("q/calibration.json"), "--out",
                 {json}, tmp);
}

TEST(OutputGuard, RenderPlanOverTheGridIsRefused) {
  TempDir tmp;
  const std::string grid = tmp.file("m.evg");
  write(grid, "grid bytes");
  expect_refused("render " + grid + " --plan " + grid, "--plan", {grid}, tmp);
}

TEST(OutputGuard, LearnModelOverItsStartModelIsRefused) {
  TempDir tmp;
  const std::string model = tmp.file("model.json");
  write(model, "{}");
  expect_refused("learn " + tmp.file("q") + " --start " + model + " --out " + model, "--out",
                 {model}, tmp);
}

TEST(OutputGuard, TwoOutputsOnOnePathAreRefused) {
  TempDir tmp;
  const std::string grid = tmp.file("m.evg");
  write(grid, "grid bytes");
  const CliRun r =
      evgrid("export " + grid + " --ply " + tmp.file("x") + " --bt " + tmp.file("x"), tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("is also the output --ply"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("x")));
}

TEST(OutputGuard, AnOutputBesideTheInputsRuns) {
  TempDir tmp;  // the guard must not refuse what is fine: the grid's reader then names the file
  const std::string grid = tmp.file("m.evg");
  write(grid, "not a grid");
  const CliRun r = evgrid("export " + grid + " --ply " + tmp.file("m.ply"), tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(r.output.find("never overwrites"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("m.evg"), std::string::npos) << r.output;
}

TEST(OutputGuard, RenderPanoramasBesideTheGridRun) {
  TempDir tmp;  // --out-dir (default ".") holds the panoramas beside the inputs: not a clash
  const std::string grid = tmp.file("m.evg");
  write(grid, "not a grid");
  const CliRun r =
      evgrid("render " + grid + " --out-dir " + tmp.file("") + " --panorama 0,0,0,0", tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(r.output.find("never overwrites"), std::string::npos) << r.output;
}

}  // namespace
