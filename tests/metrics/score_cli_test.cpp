// `evgrid score` end to end on a small constructed data set.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "evg/test/temp_dir.hpp"
#include "score_fixture.hpp"

namespace evg::metrics {
namespace {

const std::string kEvgrid = EVG_BINARY_DIR "/bin/evgrid";

/// Runs evgrid with args, stdout and stderr into `log`; returns the exit status.
int evgrid(const std::string& args, const std::string& log) {
  const int raw = std::system((kEvgrid + " " + args + " > " + log + " 2>&1").c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ScoreCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kEvgrid)) GTEST_SKIP() << "build the evgrid target first";
    truth_ = test::wall_truth();
    test::write_small_dataset(tmp_.file("data"), truth_);
    io::write_grid(tmp_.file("map.evg"), test::evidence_of(truth_));
  }
  evg::test::TempDir tmp_;
  DenseGrid<std::uint8_t> truth_;
};

TEST_F(ScoreCli, PrintsATableAndWritesJsonAndPictures) {
  const std::string log = tmp_.file("log");
  ASSERT_EQ(
      evgrid("score " + tmp_.file("map.evg") + " --truth " + tmp_.file("data") + " --json " +
                 tmp_.file("s.json") + " --pictures " + tmp_.file("pics") + " --slices 0.1,0.3",
             log),
      0)
      << read(log);
  const std::string out = read(log);
  EXPECT_NE(out.find("occ_F1"), std::string::npos) << out;
  EXPECT_NE(out.find("peak memory"), std::string::npos) << out;
  const std::string json = read(tmp_.file("s.json"));
  for (const char* key : {"\"all\"", "\"mouse\"", "\"knee\"", "\"eye\"", "\"occupied_f1_tol1\"",
                          "\"false_free_rate\"", "\"accuracy_m\"", "\"completeness_m\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_TRUE(std::filesystem::exists(tmp_.file("pics/plan.png")));
  EXPECT_TRUE(std::filesystem::exists(tmp_.file("pics/slice_0.30m.png")));
}

TEST_F(ScoreCli, ExitsThreeOnARegressionAndZeroWithinTolerance) {
  const std::string base = " --truth " + tmp_.file("data") + " --baseline " + tmp_.file("b.json");
  ASSERT_EQ(evgrid("score " + tmp_.file("map.evg") + " --truth " + tmp_.file("data") + " --json " +
                       tmp_.file("b.json"),
                   tmp_.file("log0")),
            0);
  auto worse = test::evidence_of(truth_);
  for (int j = 0; j < 16; ++j) worse.at(CellIndex(10, j, 4)) = -1.0f;  // 16 false free
  io::write_grid(tmp_.file("worse.evg"), worse);
  EXPECT_EQ(evgrid("score " + tmp_.file("worse.evg") + base, tmp_.file("log1")), 3);
  const std::string out = read(tmp_.file("log1"));
  EXPECT_NE(out.find("all false_free_rate: 0 -> 0.0833333"), std::string::npos) << out;
  EXPECT_NE(out.find("REGRESSION"), std::string::npos) << out;
  EXPECT_EQ(evgrid("score " + tmp_.file("worse.evg") + base + " --tolerance ratio=0.2,distance=0.1",
                   tmp_.file("log2")),
            0)
      << read(tmp_.file("log2"));
}

TEST_F(ScoreCli, BadInputIsAClearErrorWithStatusTwo) {
  const std::string log = tmp_.file("log");
  EXPECT_EQ(evgrid("score " + tmp_.file("map.evg") + " --truth " + tmp_.file("nowhere"), log), 2);
  EXPECT_NE(read(log).find("nowhere/dataset.json"), std::string::npos) << read(log);
  EXPECT_EQ(evgrid("score " + tmp_.file("map.evg") + " --truth " + tmp_.file("data") +
                       " --bands knee:0.8:0.15",
                   log),
            2);
  EXPECT_NE(read(log).find("knee"), std::string::npos) << read(log);
}

TEST_F(ScoreCli, TraversableBlockNeedsARobotHeight) {
  const std::string log = tmp_.file("log");
  // The fixture's data set has no ground view, so no rig height to default from.
  ASSERT_EQ(evgrid("score " + tmp_.file("map.evg") + " --truth " + tmp_.file("data") + " --json " +
                       tmp_.file("s.json"),
                   log),
            0)
      << read(log);
  EXPECT_NE(read(log).find("traversable: not scored"), std::string::npos) << read(log);
  EXPECT_NE(read(tmp_.file("s.json")).find("\"traversable\": null"), std::string::npos);
}

TEST_F(ScoreCli, TraversableBlockWithGivenRobot) {
  const std::string log = tmp_.file("log");
  ASSERT_EQ(evgrid("score " + tmp_.file("map.evg") + " --truth " + tmp_.file("data") + " --json " +
                       tmp_.file("s.json") + " --pictures " + tmp_.file("pics") +
                       " --robot-height 0.3 --robot-radius 0.05",
                   log),
            0)
      << read(log);
  // The wall at i = 10, a 1-cell radius: centres i 1..8 and 12..18, j 1..14 (15 x 14 columns
  // of 0.0025 m^2), all called so by a map that says the truth.
  const std::string out = read(log);
  EXPECT_NE(out.find("robot 0.300 m tall (from 0.020 m)"), std::string::npos) << out;
  EXPECT_NE(out.find("truly 0.5250, called and truly 0.5250"), std::string::npos) << out;
  const std::string json = read(tmp_.file("s.json"));
  for (const char* key : {"\"traversable\": {", "\"false_traversable_m2\": 0.0",
                          "\"truly_traversable_m2\": 0.525", "\"recall\": 1.0"})
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  EXPECT_TRUE(std::filesystem::exists(tmp_.file("pics/traversable.png")));
  EXPECT_NE(read(tmp_.file("pics/key.txt")).find("false traversable"), std::string::npos);
  ASSERT_EQ(evgrid("score " + tmp_.file("map.evg") + " --truth " + tmp_.file("data") +
                       " --robot-height 0.3 --robot-clearance 0.1",
                   log),
            0)
      << read(log);
  EXPECT_NE(read(log).find("robot 0.300 m tall (from 0.100 m)"), std::string::npos) << read(log);
}

TEST_F(ScoreCli, TraversableRobotDefaultsToTheRigHeightPlusThirtyCentimetres) {
  test::write_small_dataset(tmp_.file("data2"), truth_, nullptr, 0.0, {0.2, 0.2, 0.25});
  const std::string log = tmp_.file("log");
  ASSERT_EQ(evgrid("score " + tmp_.file("map.evg") + " --truth " + tmp_.file("data2"), log), 0)
      << read(log);
  EXPECT_NE(read(log).find("robot 0.500 m tall (from 0.020 m), 0.250 m in radius"),
            std::string::npos)
      << read(log);
}

TEST_F(ScoreCli, BadRobotIsStatusTwoNamingTheOption) {
  const std::string log = tmp_.file("log");
  const std::string base = "score " + tmp_.file("map.evg") + " --truth " + tmp_.file("data");
  EXPECT_EQ(evgrid(base + " --robot-radius -0.1", log), 2);
  EXPECT_NE(read(log).find("--robot-radius"), std::string::npos) << read(log);
  EXPECT_EQ(evgrid(base + " --robot-height 0.3 --robot-radius 0.4", log), 2);  // grid 0.8 m wide
  EXPECT_NE(read(log).find("--robot-radius"), std::string::npos) << read(log);
  EXPECT_EQ(evgrid(base + " --robot-height 0.9", log), 2);  // the grid's top is at 0.55 m
  EXPECT_NE(read(log).find("--robot-height"), std::string::npos) << read(log);
  EXPECT_EQ(evgrid(base + " --robot-height 0.01", log), 2);
  EXPECT_NE(read(log).find("--robot-height"), std::string::npos) << read(log);
  EXPECT_EQ(evgrid(base + " --robot-height 0.3 --robot-clearance -0.01", log), 2);
  EXPECT_NE(read(log).find("--robot-clearance"), std::string::npos) << read(log);
}

}  // namespace
}  // namespace evg::metrics
