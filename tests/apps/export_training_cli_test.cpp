// evgrid export-training from the outside: a quick data set is exported with both formats and
// a view list, and with --scene (rendered disparity); bad arguments exit 2 naming the key or
// file and leave nothing behind.
#include <gtest/gtest.h>

#include <filesystem>

#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"

namespace {
namespace fs = std::filesystem;

using evg::test::CliRun;

CliRun evgrid(const std::string& args, const evg::test::TempDir& tmp) {
  return evg::test::run_cli(EVG_EVGRID, args, tmp);
}

std::string scene() { return std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene"; }

class ExportTrainingCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new evg::test::TempDir;
    const CliRun r =
        evgrid("simulate " + scene() + " --out " + dataset() + " --quick --no-pictures", *tmp_);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  static void TearDownTestSuite() { delete tmp_; }
  static std::string dataset() { return tmp_->file("ds"); }
  static evg::test::TempDir* tmp_;
};
evg::test::TempDir* ExportTrainingCli::tmp_ = nullptr;

TEST_F(ExportTrainingCli, ExportsTheChosenViewsInBothFormats) {
  const std::string out = tmp_->file("train");
  const CliRun r = evgrid(
      "export-training " + dataset() + " --out " + out + " --format middlebury,kitti --views 0-1",
      *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 views x 3 pairs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("resampled"), std::string::npos) << r.output;
  for (const char* pair : {"cam0_cam1", "cam0_cam2", "cam2_cam1"}) {
    EXPECT_TRUE(fs::exists(out + "/stereo/" + pair + "/v001/disp0_kitti.png")) << pair;
    EXPECT_TRUE(fs::exists(out + "/stereo/" + pair + "/v001/disp0.pfm")) << pair;
    EXPECT_FALSE(fs::exists(out + "/stereo/" + pair + "/v002")) << pair;
  }
  EXPECT_TRUE(fs::exists(out + "/README"));
  EXPECT_TRUE(fs::exists(out + "/views/v000/cam2_depth_mm.png"));
  for (const auto& e : fs::directory_iterator(tmp_->path()))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

TEST_F(ExportTrainingCli, SceneRendersTheDisparity) {
  const std::string out = tmp_->file("rendered");
  const CliRun r = evgrid(
      "export-training " + dataset() + " --out " + out + " --views v003 --scene " + scene(), *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("disparity rendered from"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out + "/stereo/cam0_cam1/v003/disp0.pfm"));
  EXPECT_FALSE(fs::exists(out + "/stereo/cam0_cam1/v003/disp0_kitti.png"));
}

TEST_F(ExportTrainingCli, BadArgumentsExitTwoNamingTheKey) {
  struct Case {
    std::string args, named;
  };
  const std::string out = tmp_->file("refused");
  for (const Case& c : std::vector<Case>{
           {"--out " + dataset() + "/inside", dataset() + "/inside"},
           {"--out " + dataset(), "--out"},
           {"--out " + out + " --format png", "--format"},
           {"--out " + out + " --views 8", "v008"},
           {"--out " + out + " --views 99", "--views"},
           {"--out " + out + " --scene " + tmp_->file("missing.scene"), "missing.scene"}}) {
    const CliRun r = evgrid("export-training " + dataset() + " " + c.args, *tmp_);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.named), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dataset() + "/inside"));
  EXPECT_TRUE(fs::exists(dataset() + "/dataset.json"));
}

}  // namespace
