// `evgrid view`: --export writes the page of a run; user errors exit 2 naming the word. (The
// served page is tested in the browser: browser_test.sh.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "evg/io/grid_io.hpp"
#include "evg/test/cli_run.hpp"

namespace fs = std::filesystem;

namespace evg::viewer {
namespace {

class ViewCli : public ::testing::Test {
 protected:
  void SetUp() override {
    GridSpec s;
    s.dims = CellIndex(8, 8, 4);
    s.cell_size = 0.1;
    DenseGrid<float> grid(s, -1.0f);
    grid[5] = grid[77] = 2.0f;
    fs::create_directories(run_);
    io::write_grid(run_ + "/map.evg", grid);
    fs::create_directories(web_);
    std::ofstream(web_ + "/index.html") << "<!doctype html>";
  }
  test::CliRun view(const std::string& args) {
    return test::run_cli(EVG_EVGRID, "view " + args, tmp_);
  }
  test::TempDir tmp_;
  std::string run_ = tmp_.file("run"), web_ = tmp_.file("web");
};

TEST_F(ViewCli, ExportsThePageAndSaysWhatTheRunLacks) {
  const auto r = view(run_ + " --web " + web_ + " --export " + tmp_.file("out"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 occupied cells"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no data set"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(tmp_.file("out/index.html")));
  EXPECT_EQ(fs::file_size(tmp_.file("out/data/cells.bin")), 20u);
}

TEST_F(ViewCli, UserErrorsExit2NamingTheWord) {
  struct Case {
    std::string args, word;
  } cases[] = {
      {tmp_.file("missing"), "RUN"},
      {tmp_.path() + " --export " + tmp_.file("o"), "RUN"},  // neither grid nor data set
      {run_ + " --port 70000", "--port"},
      {run_ + " --export " + run_ + "/map.evg", "--export"},  // over the grid
      {run_ + " --web " + tmp_.file("unbuilt") + " --export " + tmp_.file("o"), "not built"},
      {run_ + " --occupied-threshold -1 --export " + tmp_.file("o"), "occupied"},
  };
  for (const auto& c : cases) {
    const auto r = view(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.word), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(tmp_.file("o")));
}

}  // namespace
}  // namespace evg::viewer
