// The cells the viewer page draws: which, in what order, with what flags and colours, and the
// byte layout of cells.bin.
#include <gtest/gtest.h>

#include "evg/core/error.hpp"
#include "evg/metrics/score_pictures.hpp"
#include "evg/viewer/viewer.hpp"

namespace evg::viewer {
namespace {

using metrics::CellVerdict;

GridSpec small_spec() {
  GridSpec s;
  s.dims = CellIndex(4, 3, 2);
  s.cell_size = 0.1;
  s.origin = Vec3(-1, 0, 0);
  return s;
}

std::uint8_t verdict(CellVerdict v) { return std::uint8_t(v); }

// Cells by linear index: 1 occupied + truly occupied (true occupied, coloured), 5 occupied +
// truly free (false occupied), 7 unknown + truly occupied (missed), 9 empty + truly occupied
// (false free), 13 occupied + unobserved, 20 occupied + truly occupied (no colour), 22 empty
// + truly free (drawn in no mode).
struct Fixture {
  DenseGrid<float> grid{small_spec(), -2.0f};
  DenseGrid<std::uint8_t> truth{small_spec(), kTruthObserved};
  io::SparseColours colours;
  Fixture() {
    for (std::size_t n : {1, 5, 13, 20}) grid[n] = 3.0f;
    grid[7] = 0.0f;
    for (std::size_t n : {1, 7, 9, 20}) truth[n] |= kTruthOccupied;
    truth[13] = 0;
    colours.spec = small_spec();
    colours.cells = {0, 1, 13};  // cell 0 is empty: its colour is never drawn
    colours.rgb = {{{9, 9, 9}}, {{10, 20, 30}}, {{40, 50, 60}}};
  }
};

TEST(ViewerCells, OccupiedFirstThenTheMissedAndFalseFreeInCellOrder) {
  Fixture f;
  const ViewCells c = collect_cells(f.grid, &f.colours, &f.truth, Thresholds{});
  ASSERT_EQ(c.size(), 6u);
  EXPECT_EQ(c.occupied, 4u);
  const GridSpec s = small_spec();
  const std::size_t expected_cells[] = {1, 5, 13, 20, 7, 9};
  for (std::size_t i = 0; i < c.size(); ++i) {
    const CellIndex ijk = s.cell_of_linear(expected_cells[i]);
    EXPECT_EQ(c.ijk[i][0], ijk.x()) << i;
    EXPECT_EQ(c.ijk[i][1], ijk.y()) << i;
    EXPECT_EQ(c.ijk[i][2], ijk.z()) << i;
  }
  EXPECT_EQ(c.flags[0], kFlagOccupied | kFlagColoured | verdict(CellVerdict::kTrueOccupied));
  EXPECT_EQ(c.flags[1], kFlagOccupied | verdict(CellVerdict::kFalseOccupied));
  EXPECT_EQ(c.flags[2], kFlagOccupied | kFlagColoured | verdict(CellVerdict::kUnobserved));
  EXPECT_EQ(c.flags[3], kFlagOccupied | verdict(CellVerdict::kTrueOccupied));
  EXPECT_EQ(c.flags[4], verdict(CellVerdict::kMissed));
  EXPECT_EQ(c.flags[5], verdict(CellVerdict::kFalseFree));
  EXPECT_EQ(c.rgb[0], (std::array<std::uint8_t, 3>{10, 20, 30}));
  EXPECT_EQ(c.rgb[2], (std::array<std::uint8_t, 3>{40, 50, 60}));
  EXPECT_EQ(c.rgb[1], (std::array<std::uint8_t, 3>{0, 0, 0}));
}

TEST(ViewerCells, WithoutTruthOnlyTheOccupiedCellsAndNoVerdict) {
  Fixture f;
  const ViewCells c = collect_cells(f.grid, nullptr, nullptr, Thresholds{});
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c.occupied, 4u);
  for (std::uint8_t flags : c.flags) EXPECT_EQ(flags, kFlagOccupied | kNoTruth);
}

TEST(ViewerCells, TheThresholdsDecideWhatIsOccupied) {
  Fixture f;
  Thresholds t;
  t.occupied = 4.0f;  // nothing reaches it: the truly occupied cells become missed
  t.empty = -0.5f;
  const ViewCells c = collect_cells(f.grid, &f.colours, &f.truth, t);
  EXPECT_EQ(c.occupied, 0u);
  ASSERT_EQ(c.size(), 4u);  // 1, 7, 20 missed (unknown), 9 false free
  EXPECT_EQ(c.flags[0], verdict(CellVerdict::kMissed));
  EXPECT_EQ(c.flags[2], verdict(CellVerdict::kFalseFree));
}

TEST(ViewerCells, RefusesColoursOrTruthOfAnotherShape) {
  Fixture f;
  GridSpec other = small_spec();
  other.cell_size = 0.2;
  f.colours.spec = other;
  EXPECT_THROW((void)collect_cells(f.grid, &f.colours, nullptr, Thresholds{}), ShapeError);
  DenseGrid<std::uint8_t> truth(other, 0);
  EXPECT_THROW((void)collect_cells(f.grid, nullptr, &truth, Thresholds{}), ShapeError);
}

TEST(ViewerCells, EncodesIndicesLittleEndianThenColoursThenFlags) {
  ViewCells c;
  c.ijk = {{1, 258, 3}, {0x1234, 0, 7}};
  c.rgb = {{{10, 11, 12}}, {{20, 21, 22}}};
  c.flags = {0x83, 0x01};
  c.occupied = 1;
  const std::vector<std::uint8_t> expected = {1, 0, 2,  1,  3,  0,  0x34, 0x12, 0,    0,
                                              7, 0, 10, 11, 12, 20, 21,   22,   0x83, 0x01};
  EXPECT_EQ(encode_cells(c), expected);
}

}  // namespace
}  // namespace evg::viewer
