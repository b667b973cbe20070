// Reading a grid and a data set's truth from disk; colour scoring; bad input.
#include "evg/metrics/score_inputs.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "evg/core/error.hpp"
#include "evg/test/temp_dir.hpp"
#include "score_fixture.hpp"

namespace evg::metrics {
namespace {

using test::evidence_of;
using test::small_spec;
using test::wall_truth;

/// Colours of every truly occupied cell: red = 10 j, green = 10 k, blue = 200.
io::SparseColours colours_of(const DenseGrid<std::uint8_t>& truth, int red_offset = 0) {
  io::SparseColours c;
  c.spec = truth.spec();
  for (std::size_t n = 0; n < truth.size(); ++n)
    if (truth[n] & kTruthOccupied) {
      const CellIndex i = c.spec.cell_of_linear(n);
      c.cells.push_back(std::uint32_t(n));
      c.rgb.push_back({std::uint8_t(10 * i.y() + red_offset), std::uint8_t(10 * i.z()), 200});
    }
  return c;
}

TEST(ScoreInputs, ColourCompanionIsNamedAfterTheGrid) {
  EXPECT_EQ(colour_companion_path("out/map.evg"), "out/map.colour.evc");
  EXPECT_EQ(colour_companion_path("out/map"), "out/map.colour.evc");
}

TEST(ScoreInputs, ReadsAndScoresFromDisk) {
  evg::test::TempDir tmp;
  const auto truth = wall_truth();
  test::write_small_dataset(tmp.path(), truth);
  io::write_grid(tmp.file("map.evg"), evidence_of(truth));
  const ScoreInputs in = load_score_inputs(tmp.file("map.evg"), tmp.path(), Thresholds{});
  EXPECT_FALSE(in.grid_colours);
  const GridScore s = score(in, ScoreParams{});
  EXPECT_EQ(*occupied_f1(s.bands[0].counts), 1.0);
  EXPECT_FALSE(s.colour);
  EXPECT_EQ(s.grid_path, tmp.file("map.evg"));
}

TEST(ScoreInputs, ColourErrorAgainstTheAlbedo) {
  evg::test::TempDir tmp;
  const auto truth = wall_truth();
  const auto albedo = colours_of(truth);
  test::write_small_dataset(tmp.path(), truth, &albedo);
  auto evidence = evidence_of(truth);
  evidence.at(CellIndex(10, 0, 0)) = 0.0f;  // not correctly occupied: its colour is not scored
  io::write_grid(tmp.file("map.evg"), evidence);
  auto grid_colours = colours_of(truth, 4);  // red off by 4 everywhere
  grid_colours.rgb[0][0] = 255;              // the unknown cell: would add a huge error
  grid_colours.cells.pop_back();             // one correct cell without colour
  grid_colours.rgb.pop_back();
  io::write_colours(tmp.file("map.colour.evc"), grid_colours);
  const GridScore s = score(load_score_inputs(tmp.file("map.evg"), tmp.path(), {}), {});
  ASSERT_TRUE(s.colour);
  EXPECT_EQ(s.colour->compared, 192u - 2u);
  EXPECT_EQ(s.colour->without_colour, 1u);
  EXPECT_DOUBLE_EQ((*s.colour->mean_abs_rgb)[0], 4.0);
  EXPECT_DOUBLE_EQ((*s.colour->rms_rgb)[0], 4.0);
  EXPECT_DOUBLE_EQ((*s.colour->mean_abs_rgb)[1], 0.0);
  EXPECT_DOUBLE_EQ(*s.colour->mean_abs, 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(*s.colour->rms, std::sqrt(16.0 / 3.0));
}

TEST(ScoreInputs, GridAndTruthOfDifferentShapesIsAShapeError) {
  evg::test::TempDir tmp;
  test::write_small_dataset(tmp.path(), wall_truth());
  GridSpec other = small_spec();
  other.cell_size = 0.04;
  io::write_grid(tmp.file("map.evg"), DenseGrid<float>(other, 0.0f));
  try {
    (void)load_score_inputs(tmp.file("map.evg"), tmp.path(), {});
    FAIL();
  } catch (const ShapeError& e) {
    EXPECT_NE(std::string(e.what()).find("map.evg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0.04"), std::string::npos) << e.what();
  }
}

TEST(ScoreInputs, TruncatedGridIsAnIoErrorNamingIt) {
  evg::test::TempDir tmp;
  const auto truth = wall_truth();
  test::write_small_dataset(tmp.path(), truth);
  io::write_grid(tmp.file("map.evg"), evidence_of(truth));
  std::filesystem::resize_file(tmp.file("map.evg"), 80 + 1000);
  try {
    (void)load_score_inputs(tmp.file("map.evg"), tmp.path(), {});
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), tmp.file("map.evg"));
  }
}

TEST(ScoreInputs, CorruptGridIsAnIoError) {
  evg::test::TempDir tmp;
  test::write_small_dataset(tmp.path(), wall_truth());
  std::ofstream(tmp.file("map.evg")) << "this is not a grid, but it is long enough to hold "
                                        "an eighty byte header, surely, yes it is, long enough.";
  EXPECT_THROW((void)load_score_inputs(tmp.file("map.evg"), tmp.path(), {}), IoError);
}

TEST(ScoreInputs, MissingTruthIsAnIoErrorNamingTheFile) {
  evg::test::TempDir tmp;
  const auto truth = wall_truth();
  test::write_small_dataset(tmp.path(), truth);
  io::write_grid(tmp.file("map.evg"), evidence_of(truth));
  std::filesystem::remove(tmp.file("truth/truth.json"));
  try {
    (void)load_score_inputs(tmp.file("map.evg"), tmp.path(), {});
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), tmp.file("truth/truth.json"));
  }
  std::filesystem::remove_all(tmp.file("truth"));
  test::write_small_dataset(tmp.path(), truth);
  std::filesystem::remove(tmp.file("truth/occupancy.evg"));
  EXPECT_THROW((void)load_score_inputs(tmp.file("map.evg"), tmp.path(), {}), IoError);
}

TEST(ScoreInputs, BadThresholdsAreInputErrors) {
  evg::test::TempDir tmp;
  EXPECT_THROW((void)load_score_inputs(tmp.file("map.evg"), tmp.path(), Thresholds{-1.f, 1.f}),
               InputError);
}

}  // namespace
}  // namespace evg::metrics
