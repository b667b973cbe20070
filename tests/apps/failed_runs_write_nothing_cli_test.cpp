// A failed command leaves no partial outputs (issue 16): every output of a command is staged
// and published together, so when one of them cannot be written the others are not left
// behind either, nor the folders made for them, and an older output stays as it was.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "evg/io/grid_io.hpp"
#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"

namespace {
namespace fs = std::filesystem;
using evg::test::CliRun;
using evg::test::TempDir;

CliRun evgrid(const std::string& args, const TempDir& tmp) {
  return evg::test::run_cli(EVG_EVGRID, args, tmp);
}

using evg::test::read_file;

/// Names in `dir` other than `keep` (staging debris, files of a failed run).
std::vector<std::string> others(const std::string& dir, const std::vector<std::string>& keep) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::find(keep.begin(), keep.end(), name) == keep.end()) out.push_back(name);
  }
  return out;
}

/// A grid with a wall of occupied cells and its colour companion.
void write_grid_with_colours(const std::string& path) {
  evg::GridSpec s;
  s.dims = evg::CellIndex(20, 20, 8);
  s.cell_size = 0.1;
  evg::DenseGrid<float> g(s, -2.0f);
  evg::io::SparseColours c;
  c.spec = s;
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 20; ++j) {
      g.at(evg::CellIndex(15, j, k)) = 3.0f;
      c.cells.push_back(std::uint32_t(s.linear(evg::CellIndex(15, j, k))));
    }
  std::sort(c.cells.begin(), c.cells.end());
  c.rgb.assign(c.cells.size(), {200, 100, 50});
  evg::io::write_grid(path, g);
  evg::io::write_colours(evg::io::colour_companion_path(path), c);
}

/// The quick data set, simulated once for the tests that need one.
class FailedRuns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir;
    const CliRun r = evgrid("simulate " + std::string(EVG_SOURCE_DIR) +
                                "/scenes/hallway.scene --quick --no-pictures --out " + dataset(),
                            *tmp_);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  static void TearDownTestSuite() { delete tmp_; }
  static std::string dataset() { return tmp_->file("ds"); }
  static TempDir* tmp_;
};
TempDir* FailedRuns::tmp_ = nullptr;

TEST(FailedRunsWriteNothing, ExportLeavesNoPlyWhenTheBtFails) {
  TempDir tmp;
  write_grid_with_colours(tmp.file("g.evg"));
  const CliRun r = evgrid("export " + tmp.file("g.evg") + " --ply " + tmp.file("x.ply") + " --bt " +
                              tmp.file("nodir/x.bt"),
                          tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("nodir' does not exist"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no output was written"), std::string::npos) << r.output;
  EXPECT_EQ(others(tmp.path(), {"g.evg", "g.colour.evc", "log.txt"}), std::vector<std::string>{})
      << r.output;
}

TEST(FailedRunsWriteNothing, ExportKeepsTheOldPlyWhenTheBtFails) {
  TempDir tmp;
  write_grid_with_colours(tmp.file("g.evg"));
  std::ofstream(tmp.file("x.ply")) << "the old cloud";
  const CliRun r = evgrid("export " + tmp.file("g.evg") + " --ply " + tmp.file("x.ply") + " --bt " +
                              tmp.file("nodir/x.bt"),
                          tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(read_file(tmp.file("x.ply")), "the old cloud");
}

TEST(FailedRunsWriteNothing, RenderLeavesNoPanoramaNorFolderWhenThePlanFails) {
  TempDir tmp;
  write_grid_with_colours(tmp.file("g.evg"));
  const CliRun r = evgrid("render " + tmp.file("g.evg") + " --panorama 0.5,1,0.4,0 --size 64 " +
                              "--panorama-height 32 --out-dir " + tmp.file("pan") + " --plan " +
                              tmp.file("nodir/plan.png"),
                          tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("pan"))) << r.output;
  EXPECT_EQ(others(tmp.path(), {"g.evg", "g.colour.evc", "log.txt"}), std::vector<std::string>{});
}

TEST(FailedRunsWriteNothing, AMissingFolderIsNamedNotADiskFull) {
  TempDir tmp;
  write_grid_with_colours(tmp.file("g.evg"));
  const CliRun r = evgrid("export " + tmp.file("g.evg") + " --plan " + tmp.file("no/p.png"), tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("disk full"), std::string::npos) << r.output;
}

TEST_F(FailedRuns, MapSaveModelIntoAMissingFolderLeavesNoGrid) {
  TempDir tmp;
  const CliRun r = evgrid("map " + dataset() + " --views 0-1 --out " + tmp.file("m.evg") +
                              " --save-model " + tmp.file("nodir/x.json"),
                          tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("nodir"), std::string::npos) << r.output;
  EXPECT_EQ(others(tmp.path(), {"log.txt"}), std::vector<std::string>{}) << r.output;
}

TEST_F(FailedRuns, LearnWhoseCurveFailsLeavesNoModel) {
  TempDir tmp;
  const CliRun r = evgrid("learn " + dataset() + " --out " + tmp.file("m.json") +
                              " --max-evals 1 --stride 4 --no-overhead --params occupied_weight" +
                              " --curve " + tmp.file("nodir/c.png"),
                          tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("m.json"))) << r.output;
  // What --resume continues from is kept on purpose; nothing else.
  EXPECT_EQ(others(tmp.path(), {"log.txt", "m.checkpoint.json", "m.ranges"}),
            std::vector<std::string>{});
}

TEST_F(FailedRuns, MapOverAnOldGridReplacesItWholeAndLeavesNoStaging) {
  TempDir tmp;
  std::ofstream(tmp.file("m.evg")) << "old";
  const CliRun r = evgrid("map " + dataset() + " --views 0-1 --out " + tmp.file("m.evg"), tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(evg::io::read_grid_f32(tmp.file("m.evg")).spec().dims.x(), 128);
  EXPECT_EQ(others(tmp.path(), {"log.txt", "m.evg"}), std::vector<std::string>{});
}

TEST_F(FailedRuns, OutOfMemoryIsAClearUserErrorNotAnInternalOne) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizers reserve more address space than the limit below allows";
#endif
  TempDir tmp;  // issue 16: out of memory was exit 70 with the library's raw text
  fs::copy(dataset(), tmp.file("big"), fs::copy_options::recursive);
  std::ifstream in(tmp.file("big/dataset.json"));
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string dims = "\"dims\": [", big = "\"dims\": [2048, 2048, 200], \"was\": [";
  ASSERT_NE(text.find(dims), std::string::npos) << text.substr(0, 300);
  text.replace(text.find(dims), dims.size(), big);  // 3.4 GB of float cells
  std::ofstream(tmp.file("big/dataset.json")) << text;
  const std::string log = tmp.file("log.txt");
  const std::string cmd = "(ulimit -v 2500000; " + std::string(EVG_EVGRID) + " map " +
                          tmp.file("big") + " --out " + tmp.file("m.evg") + ") > " + log + " 2>&1";
  const int raw = std::system(cmd.c_str());
  const std::string output = read_file(log);
  ASSERT_TRUE(WIFEXITED(raw)) << output;
  EXPECT_EQ(WEXITSTATUS(raw), 2) << output;
  EXPECT_NE(output.find("memory"), std::string::npos) << output;
  EXPECT_EQ(output.find("internal error"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(tmp.file("m.evg")));
}

TEST_F(FailedRuns, ScoreWhosePicturesFailLeavesNoJson) {
  TempDir tmp;
  ASSERT_EQ(evgrid("map " + dataset() + " --views 0-1 --out " + tmp.file("m.evg"), tmp).status, 0);
  std::ofstream(tmp.file("file")) << "a file where the pictures' folder would go";
  const CliRun r = evgrid("score " + tmp.file("m.evg") + " --truth " + dataset() + " --json " +
                              tmp.file("s.json") + " --pictures " + tmp.file("file/pics"),
                          tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("file/pics"), std::string::npos) << r.output;
  EXPECT_EQ(others(tmp.path(), {"log.txt", "m.evg", "file"}), std::vector<std::string>{})
      << r.output;
}

}  // namespace
