// evgrid stereo and evgrid map with --rubber-sheet, from the outside: the field file is
// written with one history entry per view, the fine search narrows to 1 px unless told
// otherwise, and bad or contradictory options exit 2 naming the option.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "evg/io/ranges_io.hpp"
#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"
#include "quick_hallway_cli.hpp"

namespace {
namespace fs = std::filesystem;

using evg::test::CliRun;

using evg::test::evgrid;
using evg::test::read_json;

class RubberSheetCli : public evg::test::QuickHallwayCli {};

TEST_F(RubberSheetCli, StereoWritesTheFieldViewByViewWithAOnePixelSearch) {
  const std::string field = tmp_->file("field.json"), ranges = tmp_->file("r.evr");
  CliRun r = evgrid(
      "stereo " + dataset() + " --views 0,1,2 --rubber-sheet-out " + field + " --out " + ranges,
      *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("fine radius 1 px"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rubber sheet from 3 views"), std::string::npos) << r.output;
  EXPECT_EQ(evg::io::read_ranges(ranges).views.size(), 3u);
  const nlohmann::json j = read_json(field);
  EXPECT_EQ(j["format"], "evgrid-rubber-sheet");
  EXPECT_EQ(j["reference_camera"], 0);
  EXPECT_EQ(j["views"], 3);
  ASSERT_EQ(j["history"].size(), 3u);
  EXPECT_EQ(j["history"][0]["view"], "v000");
  ASSERT_EQ(j["cameras"].size(), 3u);
  for (const auto& cam : j["cameras"]) {
    EXPECT_EQ(cam["offsets_px"].size(), 48u);
    EXPECT_EQ(cam["centres_px"].size(), 48u);
  }
  for (const auto& o : j["cameras"][0]["offsets_px"]) EXPECT_EQ(o[0], 0.0);  // the reference

  // An explicit radius wins over the sheet's 1 px.
  r = evgrid("stereo " + dataset() + " --views 0 --rubber-sheet --fine-radius 2 --out " +
                 tmp_->file("r2.evr"),
             *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("fine radius 2 px"), std::string::npos) << r.output;
}

TEST_F(RubberSheetCli, MapLearnsTheFieldAsItMaps) {
  const std::string field = tmp_->file("map-field.json");
  const CliRun r = evgrid("map " + dataset() + " --views 0,1 --rubber-sheet-out " + field +
                              " --out " + tmp_->file("m.evg"),
                          *tmp_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(tmp_->file("m.evg")));
  EXPECT_EQ(read_json(field)["history"].size(), 2u);
}

TEST_F(RubberSheetCli, BadOptionsExitTwoNamingThem) {
  CliRun r = evgrid("stereo " + dataset() + " --views 0 --rubber-sheet --rubber-sheet-cells 8by6" +
                        " --out " + tmp_->file("x.evr"),
                    *tmp_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--rubber-sheet-cells"), std::string::npos) << r.output;
  r = evgrid("stereo " + dataset() + " --views 0 --rubber-sheet --rubber-sheet-memory 2 --out " +
                 tmp_->file("x.evr"),
             *tmp_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("memory"), std::string::npos) << r.output;
  r = evgrid("map " + dataset() + " --rubber-sheet --ranges " + tmp_->file("r.evr") + " --out " +
                 tmp_->file("x.evg"),
             *tmp_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--rubber-sheet"), std::string::npos) << r.output;
  r = evgrid("stereo " + dataset() + " --views 0 --rubber-sheet-out " + dataset() +
                 "/dataset.json --out " + tmp_->file("x.evr"),
             *tmp_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--rubber-sheet-out"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp_->file("x.evr")));
}

}  // namespace
