// evgrid register and evgrid stress-registration from the outside, on the quick hallway: a
// stop's map registers against the other stops', bad input exits 2 naming what is wrong, and
// the stress run writes its table (and its plot where matplotlib is installed).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "evg/io/grid_io.hpp"
#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"

namespace {
namespace fs = std::filesystem;

using evg::test::CliRun;

CliRun evgrid(const std::string& args, const evg::test::TempDir& tmp) {
  return evg::test::run_cli(EVG_EVGRID, args, tmp);
}

class RegisterCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new evg::test::TempDir;
    CliRun r = evgrid("simulate " + std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene --out " +
                          dataset() + " --quick --no-pictures",
                      *tmp_);
    ASSERT_EQ(r.status, 0) << r.output;
    r = evgrid("map " + dataset() + " --views 0,1 --out " + partial(), *tmp_);
    ASSERT_EQ(r.status, 0) << r.output;
    r = evgrid("map " + dataset() + " --views 2-7 --out " + working(), *tmp_);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  static void TearDownTestSuite() { delete tmp_; }
  static std::string dataset() { return tmp_->file("ds"); }
  static std::string partial() { return tmp_->file("stop0.evg"); }
  static std::string working() { return tmp_->file("others.evg"); }
  static evg::test::TempDir* tmp_;
};
evg::test::TempDir* RegisterCli::tmp_ = nullptr;

TEST_F(RegisterCli, PrintsAndWritesThePoseItsInformationAndTheWeakDirections) {
  const std::string json = tmp_->file("r.json");
  const CliRun r = evgrid("register " + partial() + " " + working() +
                              " --init 0.02,0,0,0,0,1 --samples 5000 --json " + json,
                          *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* s : {"T_working_partial", "converged", "iterations", "weak directions", "ms"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["information"].size(), 6u);
  EXPECT_EQ(j["covariance"][5].size(), 6u);
  EXPECT_TRUE(j["converged"].is_boolean());
  EXPECT_TRUE(j["weak_directions"].is_array());
  EXPECT_EQ(j["T_working_partial"]["translation_m"].size(), 3u);
}

TEST_F(RegisterCli, ABadInitValueExitsTwoNamingIt) {
  const CliRun r = evgrid("register " + partial() + " " + working() + " --init 1,2,3", *tmp_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--init"), std::string::npos) << r.output;
}

TEST_F(RegisterCli, APoseFileThatDoesNotParseExitsTwoNamingIt) {
  const std::string pose = tmp_->file("guess.txt");
  std::ofstream(pose) << "0 0 0 1 0 0\n";
  const CliRun r = evgrid("register " + partial() + " " + working() + " --init " + pose, *tmp_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("guess.txt:1"), std::string::npos) << r.output;
}

TEST_F(RegisterCli, GridsOfDifferentCellSizeExitTwoNamingBoth) {
  evg::GridSpec spec = evg::io::read_grid_info(working()).spec;
  spec.cell_size *= 2;
  const std::string other = tmp_->file("coarse.evg");
  evg::io::write_grid(other, evg::DenseGrid<float>(spec, 1.0f));
  const CliRun r = evgrid("register " + partial() + " " + other, *tmp_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("stop0.evg"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("coarse.evg"), std::string::npos) << r.output;
}

TEST_F(RegisterCli, StressRegistrationWritesItsTable) {
  const std::string out = tmp_->file("stress");
  const CliRun r = evgrid("stress-registration " + dataset() + " --quick --out " + out, *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(out + "/registration.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["stops"].size(), 4u);             // the quick hallway: 4 stops
  EXPECT_EQ(j["trials"].size(), 4u * 4u * 5u);  // stops x error families x sizes
  EXPECT_FALSE(j["summary"].empty());
  for (const auto& t : j["trials"]) {
    EXPECT_TRUE(t["weak"].is_boolean());
    EXPECT_GE(t["worst_displacement_m"].get<double>(), 0.0);
    // The first guess, for peers to start from: a rigid 3 x 4, the identity at size 0.
    const auto& T = t["injected_pose"];
    ASSERT_EQ(T.size(), 3u);
    Eigen::Matrix3d R;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) R(a, b) = T[a][b].get<double>();
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
    const Eigen::Vector3d shift(T[0][3].get<double>(), T[1][3].get<double>(),
                                T[2][3].get<double>());
    if (t["level"] == 0) {
      EXPECT_NEAR((R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
      EXPECT_NEAR(shift.norm(), 0.0, 1e-12);
    }
  }
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(out + "/registration.png")) << r.output;
  }
  EXPECT_EQ(j["samples_from"], "evidence");
  EXPECT_EQ(j["residual"], "match");
}

TEST_F(RegisterCli, StressRegistrationOnTheHitsTakesOneMinus) {
  const std::string out = tmp_->file("stress-hits");
  const CliRun r = evgrid(
      "stress-registration " + dataset() + " --quick --stops 1 --samples-from hits --out " + out,
      *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(out + "/registration.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["samples_from"], "hits");
  EXPECT_EQ(j["residual"], "one-minus");
  ASSERT_EQ(j["stops"].size(), 1u);
  EXPECT_GT(j["stops"][0]["samples"].get<int>(), 0);
  EXPECT_EQ(j["trials"].size(), 4u * 5u);
}

}  // namespace
