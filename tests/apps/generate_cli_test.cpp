// evgrid generate from the command line: the same seed writes the same bytes wherever the world
// goes, its models are copied beside it, the world simulates, and bad input exits 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(GenerateCli, TheSameSeedWritesTheSameBytesInAnyFolderWithItsModelsBesideIt) {
  evg::test::TempDir tmp;
  const auto a = evg::test::run_cli(EVG_EVGRID, "generate 42 --style office --out " +
                                                    tmp.file("a/world.scene"), tmp);
  ASSERT_EQ(a.status, 0) << a.output;
  EXPECT_NE(a.output.find("stops x 4 headings"), std::string::npos) << a.output;
  const auto b = evg::test::run_cli(EVG_EVGRID, "generate 42 --style office --out " +
                                                    tmp.file("b/deeper/w.scene"), tmp);
  ASSERT_EQ(b.status, 0) << b.output;
  EXPECT_EQ(read(tmp.file("a/world.scene")), read(tmp.file("b/deeper/w.scene")));
  // Every model file the scene names is beside it, and no scratch folder is left.
  const std::string text = read(tmp.file("a/world.scene"));
  for (std::size_t at = text.find("file: "); at != std::string::npos;
       at = text.find("file: ", at + 1)) {
    const std::string name = text.substr(at + 6, text.find(',', at) - at - 6);
    EXPECT_TRUE(fs::is_regular_file(tmp.file("a/" + name))) << name;
  }
  for (const auto& entry : fs::directory_iterator(tmp.file("a")))
    EXPECT_TRUE(entry.path().filename() == "world.scene" || entry.path().filename() == "assets")
        << entry.path();
}

TEST(GenerateCli, AGeneratedWorldSimulates) {
  evg::test::TempDir tmp;
  ASSERT_EQ(evg::test::run_cli(EVG_EVGRID, "generate 7 --style loop --out " + tmp.file("w.scene"),
                               tmp)
                .status,
            0);
  const auto r = evg::test::run_cli(
      EVG_EVGRID, "simulate " + tmp.file("w.scene") + " --out " + tmp.file("ds") + " --quick", tmp);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::is_regular_file(tmp.file("ds/dataset.json")));
}

TEST(GenerateCli, BadInputExitsTwoNamingItAndWritesNothing) {
  evg::test::TempDir tmp;
  const std::string out = tmp.file("w.scene");
  auto r = evg::test::run_cli(EVG_EVGRID, "generate 1 --style castle --out " + out, tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("castle"), std::string::npos) << r.output;
  r = evg::test::run_cli(EVG_EVGRID, "generate 1 --out " + tmp.file("w.txt"), tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(".scene"), std::string::npos) << r.output;
  r = evg::test::run_cli(EVG_EVGRID, "generate -3 --out " + out, tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  r = evg::test::run_cli(EVG_EVGRID, "generate 1 --robot-radius 2 --out " + out, tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("robot_radius_m"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // A different model file already where the world's would go is kept, and nothing is written.
  fs::create_directories(tmp.file("assets"));
  std::ofstream(tmp.file("assets/poster.obj")) << "# someone else's poster\n";
  std::ofstream(tmp.file("assets/bin.ply")) << "# someone else's bin\n";
  std::ofstream(tmp.file("assets/bench.obj")) << "# someone else's bench\n";
  r = evg::test::run_cli(EVG_EVGRID, "generate 3 --style office --out " + out, tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("a different file is already there"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(read(tmp.file("assets/poster.obj")), "# someone else's poster\n");
}

}  // namespace
