// Plan views and slices colour each cell by truth x prediction.
#include "evg/metrics/score_pictures.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "evg/metrics/grid_score.hpp"
#include "evg/test/temp_dir.hpp"
#include "score_fixture.hpp"

namespace evg::metrics {
namespace {

using test::evidence_of;
using test::small_spec;
using test::wall_truth;

std::array<std::uint8_t, 3> pixel(const ImageU8& im, int x, int y) {
  return {im.at(x, y, 0), im.at(x, y, 1), im.at(x, y, 2)};
}

/// Pixel of cell (i, j) in a picture with y up.
std::array<std::uint8_t, 3> cell_pixel(const ImageU8& im, int i, int j, int scale = 1) {
  return pixel(im, i * scale, im.height - 1 - j * scale);
}

TEST(ScorePictures, VerdictColoursAreDistinct) {
  std::set<std::array<std::uint8_t, 3>> colours;
  for (int v = 0; v < kVerdictCount; ++v) colours.insert(verdict_colour(CellVerdict(v)));
  EXPECT_EQ(colours.size(), std::size_t(kVerdictCount));
}

TEST(ScorePictures, VerdictsFollowTruthAndClass) {
  const auto occ = std::uint8_t(kTruthOccupied | kTruthObserved);
  const auto free = std::uint8_t(kTruthObserved);
  EXPECT_EQ(verdict_of(std::uint8_t(CellClass::kEmpty), occ), CellVerdict::kFalseFree);
  EXPECT_EQ(verdict_of(std::uint8_t(CellClass::kUnknown), occ), CellVerdict::kMissed);
  EXPECT_EQ(verdict_of(std::uint8_t(CellClass::kOccupied), occ), CellVerdict::kTrueOccupied);
  EXPECT_EQ(verdict_of(std::uint8_t(CellClass::kOccupied), free), CellVerdict::kFalseOccupied);
  EXPECT_EQ(verdict_of(std::uint8_t(CellClass::kEmpty), free), CellVerdict::kTrueEmpty);
  EXPECT_EQ(verdict_of(std::uint8_t(CellClass::kOccupied), kTruthOccupied),
            CellVerdict::kUnobserved);
}

TEST(ScorePictures, SliceAndPlanShowTheErrors) {
  const auto truth = wall_truth();
  auto evidence = evidence_of(truth);
  evidence.at(CellIndex(10, 3, 5)) = -1.0f;  // false free at height 0.225 m
  evidence.at(CellIndex(10, 4, 5)) = 0.0f;   // missed
  evidence.at(CellIndex(2, 7, 5)) = 1.0f;    // false occupied
  const auto classes = classify(evidence, {});
  const ImageU8 slice = slice_picture(classes, truth, 0.0, 0.23, 2);
  EXPECT_EQ(slice.width, 40);
  EXPECT_EQ(slice.height, 32);
  EXPECT_EQ(cell_pixel(slice, 10, 3, 2), verdict_colour(CellVerdict::kFalseFree));
  EXPECT_EQ(cell_pixel(slice, 10, 4, 2), verdict_colour(CellVerdict::kMissed));
  EXPECT_EQ(cell_pixel(slice, 2, 7, 2), verdict_colour(CellVerdict::kFalseOccupied));
  EXPECT_EQ(cell_pixel(slice, 10, 0, 2), verdict_colour(CellVerdict::kTrueOccupied));
  EXPECT_EQ(cell_pixel(slice, 5, 5, 2), verdict_colour(CellVerdict::kTrueEmpty));
  const ImageU8 other = slice_picture(classes, truth, 0.0, 0.30, 1);
  EXPECT_EQ(cell_pixel(other, 10, 3), verdict_colour(CellVerdict::kTrueOccupied));

  const ImageU8 plan = plan_picture(classes, truth, 0.0, PictureParams{});
  EXPECT_EQ(cell_pixel(plan, 10, 3), verdict_colour(CellVerdict::kFalseFree));  // most severe
  EXPECT_EQ(cell_pixel(plan, 2, 7), verdict_colour(CellVerdict::kFalseOccupied));
  EXPECT_EQ(cell_pixel(plan, 10, 9), verdict_colour(CellVerdict::kTrueOccupied));
}

TEST(ScorePictures, WritesPlanSlicesAndKey) {
  evg::test::TempDir tmp;
  const auto truth = wall_truth();
  const auto classes = classify(evidence_of(truth), {});
  PictureParams p;
  p.slice_heights_m = {0.1, 0.5};
  const auto written = write_score_pictures(tmp.file("pics"), classes, truth, 0.0, p);
  ASSERT_EQ(written.size(), 4u);
  for (const auto& f : written) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  const ImageU8 back = io::read_image_u8(tmp.file("pics/slice_0.10m.png"));
  EXPECT_EQ(cell_pixel(back, 10, 2), verdict_colour(CellVerdict::kTrueOccupied));
  EXPECT_FALSE(std::filesystem::exists(tmp.file("pics.partial")));
}

/// The colours found above the map (the key) of a written picture whose map has map_height rows.
std::set<std::array<std::uint8_t, 3>> key_colours(const ImageU8& im, int map_height) {
  std::set<std::array<std::uint8_t, 3>> found;
  for (int y = 0; y < im.height - map_height; ++y)
    for (int x = 0; x < im.width; ++x) found.insert(pixel(im, x, y));
  return found;
}

TEST(ScorePictures, EveryWrittenPictureCarriesItsKey) {
  evg::test::TempDir tmp;
  const auto truth = wall_truth();
  const auto classes = classify(evidence_of(truth), {});
  RobotParams robot;
  robot.height_m = 0.3;
  robot.radius_m = 0.05;
  const TraversableScore t = score_traversable(classes, truth, 0.0, robot);
  PictureParams p;
  p.slice_heights_m = {0.1};
  p.pixels_per_cell = 2;
  write_score_pictures(tmp.file("pics"), classes, truth, 0.0, p, &t);
  for (const char* name : {"plan.png", "slice_0.10m.png"}) {
    const ImageU8 im = io::read_image_u8(tmp.file("pics/") + name);
    ASSERT_GT(im.height, 32) << name;  // 16 rows of cells at scale 2, and the key above
    const auto key = key_colours(im, 32);
    for (int v = 0; v < kVerdictCount; ++v)
      EXPECT_TRUE(key.count(verdict_colour(CellVerdict(v)))) << name << " " << v;
    EXPECT_EQ(cell_pixel(im, 10, 2, 2), verdict_colour(CellVerdict::kTrueOccupied)) << name;
  }
  const ImageU8 im = io::read_image_u8(tmp.file("pics/traversable.png"));
  const auto key = key_colours(im, 32);
  for (int v = 0; v < kTraversableVerdictCount; ++v)
    EXPECT_TRUE(key.count(traversable_colour(TraversableVerdict(v)))) << v;
  EXPECT_EQ(cell_pixel(im, 10, 5, 2), traversable_colour(TraversableVerdict::kNotTraversable));
  EXPECT_EQ(cell_pixel(im, 5, 5, 2), traversable_colour(TraversableVerdict::kCalled));
}

TEST(ScorePictures, SliceOutsideTheGridIsAnInputErrorAndWritesNothing) {
  evg::test::TempDir tmp;
  const auto truth = wall_truth();
  const auto classes = classify(evidence_of(truth), {});
  PictureParams p;
  p.slice_heights_m = {0.1, 1.2};  // the grid ends at 0.55 m
  EXPECT_THROW(write_score_pictures(tmp.file("pics"), classes, truth, 0.0, p), InputError);
  EXPECT_FALSE(std::filesystem::exists(tmp.file("pics")));
}

}  // namespace
}  // namespace evg::metrics
