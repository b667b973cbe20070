// evgrid simulate from the outside: help, a quick run, and bad input that must write nothing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "evg/io/dataset.hpp"
#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"

namespace {
namespace fs = std::filesystem;

using evg::test::CliRun;

CliRun evgrid(const std::string& args, const evg::test::TempDir& tmp) {
  return evg::test::run_cli(EVG_EVGRID, args, tmp);
}

const std::string kHallway = std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene";

TEST(SimulateCli, HelpNamesEveryOption) {
  evg::test::TempDir tmp;
  const CliRun r = evgrid("simulate --help", tmp);
  EXPECT_EQ(r.status, 0);
  for (const char* option :
       {"--out", "--seed", "--quick", "--pose-noise", "--no-imperfections", "--threads"})
    EXPECT_NE(r.output.find(option), std::string::npos) << option;
}

TEST(SimulateCli, QuickRunWritesADataSetAndReportsIt) {
  evg::test::TempDir tmp;
  const std::string out = tmp.file("ds");
  const CliRun r = evgrid("simulate " + kHallway + " --out " + out +
                              " --quick --seed 3 --pose-noise jitter=0.01m,0.5deg --no-pictures",
                          tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("peak memory"), std::string::npos);
  EXPECT_NE(r.output.find("calibration residual"), std::string::npos);
  const evg::io::Dataset d = evg::io::read_dataset(out);
  EXPECT_EQ(d.seed, 3u);
  EXPECT_DOUBLE_EQ(evg::io::read_truth(out).pose_noise.jitter_m, 0.01);
}

TEST(SimulateCli, MissingSceneFailsNamingItAndWritesNothing) {
  evg::test::TempDir tmp;
  const std::string out = tmp.file("ds");
  const CliRun r = evgrid("simulate " + tmp.file("no_such.scene") + " --out " + out, tmp);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("no_such.scene"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
}

TEST(SimulateCli, BadPoseNoiseFailsNamingTheSpecAndWritesNothing) {
  evg::test::TempDir tmp;
  const std::string out = tmp.file("ds");
  const CliRun r =
      evgrid("simulate " + kHallway + " --quick --out " + out + " --pose-noise jitter=5", tmp);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--pose-noise"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("jitter=5"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
}

}  // namespace
