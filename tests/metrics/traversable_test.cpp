// The traversable floor against analytic rooms whose areas are counted by hand.
#include "evg/metrics/traversable.hpp"

#include <gtest/gtest.h>

#include "evg/core/error.hpp"
#include "evg/metrics/grid_score.hpp"
#include "evg/metrics/score_pictures.hpp"
#include "score_fixture.hpp"

namespace evg::metrics {
namespace {

constexpr double kCell = 0.05;
constexpr double kCellArea = kCell * kCell;

/// 40 x 30 x 16 cells of 5 cm, origin (0, 0, -0.05), floor_z 0: layer k spans
/// [0.05 k - 0.05, 0.05 k]; the grid's top is 0.75 m above the floor.
GridSpec room_spec() {
  GridSpec s;
  s.dims = CellIndex(40, 30, 16);
  s.cell_size = kCell;
  s.origin = Vec3(0, 0, -0.05);
  return s;
}

/// A closed room: walls on the grid's border columns (i = 0, 39; j = 0, 29), a floor slab in
/// layer 0, all observed. The free interior is 38 x 28 columns (i 1..38, j 1..28).
DenseGrid<std::uint8_t> room_truth() {
  const GridSpec s = room_spec();
  DenseGrid<std::uint8_t> t(s, kTruthObserved);
  for (int k = 0; k < s.dims.z(); ++k)
    for (int j = 0; j < s.dims.y(); ++j)
      for (int i = 0; i < s.dims.x(); ++i)
        if (k == 0 || i == 0 || j == 0 || i == s.dims.x() - 1 || j == s.dims.y() - 1)
          t.at(CellIndex(i, j, k)) |= kTruthOccupied;
  return t;
}

void add_box(DenseGrid<std::uint8_t>& t, CellIndex lo, CellIndex hi) {
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) t.at(CellIndex(i, j, k)) |= kTruthOccupied;
}

/// Robot 0.4 m tall (layers 1..8, centres 0.025 to 0.375 m), 0.1 m = 2 cells in radius.
RobotParams small_robot() {
  RobotParams r;
  r.height_m = 0.4;
  r.radius_m = 0.1;
  return r;
}

TraversableScore score_of(const DenseGrid<std::uint8_t>& truth, const DenseGrid<float>& evidence,
                          const RobotParams& robot = small_robot()) {
  return score_traversable(classify(evidence, Thresholds{}), truth, 0.0, robot);
}

TEST(Traversable, RobotColumnCoversTheLayersItOverlaps) {
  EXPECT_EQ(robot_layers(room_spec(), 0.0, small_robot()), std::make_pair(1, 8));
  RobotParams taller = small_robot();
  taller.height_m = 0.43;  // above layer 9's centre (0.425 m)
  EXPECT_EQ(robot_layers(room_spec(), 0.0, taller), std::make_pair(1, 9));
  RobotParams high_clearance = small_robot();
  high_clearance.clearance_m = 0.03;  // above layer 1's centre (0.025 m)
  EXPECT_EQ(robot_layers(room_spec(), 0.0, high_clearance), std::make_pair(2, 8));
}

TEST(Traversable, EmptyRoomIsItsInteriorLessTheRadiusBorder) {
  const auto truth = room_truth();
  const TraversableScore t = score_of(truth, test::evidence_of(truth));
  // Centres at least 2 cells from the walls: (38 - 4) x (28 - 4) columns.
  EXPECT_EQ(t.truly_traversable, 34u * 24u);
  EXPECT_DOUBLE_EQ(t.area_m2(t.truly_traversable), 34 * 24 * kCellArea);  // 2.04 m^2
  EXPECT_EQ(t.traversable_called, 34u * 24u);
  EXPECT_EQ(t.called_traversable, 34u * 24u);
  EXPECT_EQ(t.traversable_missed, 0u);
  EXPECT_EQ(t.false_traversable, 0u);
  EXPECT_EQ(t.seen, 40u * 30u);
  EXPECT_EQ(t.recall(), 1.0);
  EXPECT_EQ(t.plan[3 + 40 * 3], TraversableVerdict::kCalled);
  EXPECT_EQ(t.plan[2 + 40 * 3], TraversableVerdict::kNotTraversable);  // 2 cells from the wall
}

TEST(Traversable, RadiusChangesTheBorder) {
  const auto truth = room_truth();
  const auto evidence = test::evidence_of(truth);
  RobotParams r = small_robot();
  r.radius_m = 0.0;  // the column alone
  EXPECT_EQ(score_of(truth, evidence, r).truly_traversable, 38u * 28u);
  r.radius_m = 0.12;  // 2.4 cells: still reaches only 2 cells along the axes
  EXPECT_EQ(score_of(truth, evidence, r).truly_traversable, 34u * 24u);
  r.radius_m = 0.15;  // 3 cells
  EXPECT_EQ(score_of(truth, evidence, r).truly_traversable, 32u * 22u);
}

TEST(Traversable, FootprintIsADiscNotASquare) {
  auto truth = room_truth();
  add_box(truth, CellIndex(20, 15, 3), CellIndex(20, 15, 3));  // one cell, 0.1-0.15 m up
  const TraversableScore t = score_of(truth, test::evidence_of(truth));
  // The centres within 2 cells of (20, 15): rows of half-width 0, 1, 2, 1, 0 -> 13, not 25.
  EXPECT_EQ(t.truly_traversable, 34u * 24u - 13u);
  EXPECT_EQ(t.plan[21 + 40 * 16], TraversableVerdict::kNotTraversable);  // diagonal neighbour
  EXPECT_EQ(t.plan[22 + 40 * 17], TraversableVerdict::kCalled);          // sqrt(8) > 2 cells
}

TEST(Traversable, BoxTheMapMissesIsFalseTraversableWithItsExactArea) {
  const auto room = room_truth();
  auto truth = room_truth();
  add_box(truth, CellIndex(15, 10, 1), CellIndex(19, 13, 4));  // 5 x 4 columns, 0-0.2 m
  const TraversableScore t = score_of(truth, test::evidence_of(room));
  // The box dilated by the 2-cell disc: rows j 10..13 of i 13..21 (4 x 9), j 9 and 14 of
  // i 14..20 (2 x 7), j 8 and 15 of i 15..19 (2 x 5): 60 columns, all inside the room's
  // traversable part, where the map (which never saw the box) calls the footprint free.
  EXPECT_EQ(t.false_traversable, 60u);
  EXPECT_DOUBLE_EQ(t.area_m2(t.false_traversable), 60 * kCellArea);  // 0.15 m^2
  EXPECT_EQ(t.truly_traversable, 34u * 24u - 60u);
  EXPECT_EQ(t.traversable_called, 34u * 24u - 60u);
  EXPECT_EQ(t.called_traversable, 34u * 24u);
  EXPECT_EQ(t.recall(), 1.0);
  EXPECT_EQ(t.plan[13 + 40 * 10], TraversableVerdict::kFalseTraversable);
  EXPECT_EQ(t.plan[12 + 40 * 10], TraversableVerdict::kCalled);

  // The same box, mapped: no collision risk, the same truly traversable area.
  const TraversableScore mapped = score_of(truth, test::evidence_of(truth));
  EXPECT_EQ(mapped.false_traversable, 0u);
  EXPECT_EQ(mapped.traversable_called, 34u * 24u - 60u);
}

TEST(Traversable, HeightDecidesWhetherAHighShelfCounts) {
  const auto room = room_truth();
  auto truth = room_truth();
  add_box(truth, CellIndex(15, 10, 10), CellIndex(19, 13, 11));  // 0.45-0.55 m up
  const auto evidence = test::evidence_of(room);                 // the map misses it
  EXPECT_EQ(score_of(truth, evidence).false_traversable, 0u);    // the 0.4 m robot passes under
  RobotParams tall = small_robot();
  tall.height_m = 0.6;
  const TraversableScore t = score_of(truth, evidence, tall);
  EXPECT_EQ(t.false_traversable, 60u);
  EXPECT_EQ(t.truly_traversable, 34u * 24u - 60u);
}

TEST(Traversable, MapThatCallsNothingFreeHasRecallZero) {
  const auto truth = room_truth();
  const DenseGrid<float> unknown(truth.spec(), 0.0f);  // every cell between the thresholds
  const TraversableScore t = score_of(truth, unknown);
  EXPECT_EQ(t.truly_traversable, 34u * 24u);
  EXPECT_EQ(t.traversable_called, 0u);
  EXPECT_EQ(t.traversable_missed, 34u * 24u);
  EXPECT_EQ(t.called_traversable, 0u);
  EXPECT_EQ(t.false_traversable, 0u);
  EXPECT_EQ(t.recall(), 0.0);
  EXPECT_EQ(t.plan[10 + 40 * 10], TraversableVerdict::kMissed);
}

TEST(Traversable, OneUnknownCellInTheFootprintColumnIsNotFree) {
  const auto truth = room_truth();
  auto evidence = test::evidence_of(truth);
  evidence.at(CellIndex(20, 15, 8)) = 0.0f;  // unknown, in the column's top layer
  const TraversableScore t = score_of(truth, evidence);
  EXPECT_EQ(t.traversable_missed, 13u);
  evidence.at(CellIndex(20, 15, 8)) = -0.5f;  // on the threshold: still not below it
  EXPECT_EQ(score_of(truth, evidence).traversable_missed, 13u);
  evidence.at(CellIndex(20, 15, 8)) = -0.51f;
  EXPECT_EQ(score_of(truth, evidence).traversable_missed, 0u);
  evidence.at(CellIndex(20, 15, 9)) = 0.0f;  // above the robot: no matter
  EXPECT_EQ(score_of(truth, evidence).traversable_missed, 0u);
}

TEST(Traversable, UnseenColumnsAreNotScoredButTheirCollisionRiskIs) {
  const auto room = room_truth();
  auto truth = room_truth();
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 10; ++i) truth.at(CellIndex(i, j, k)) &= std::uint8_t(~kTruthObserved);
  add_box(truth, CellIndex(5, 15, 1), CellIndex(5, 15, 1));  // unseen, unmapped obstacle
  const TraversableScore t = score_of(truth, test::evidence_of(room));
  EXPECT_EQ(t.seen, 30u * 30u);
  EXPECT_EQ(t.truly_traversable, 27u * 24u);  // centres i 10..36, j 3..26
  EXPECT_EQ(t.false_traversable, 13u);        // the map would still drive into the box
  EXPECT_EQ(t.plan[5 + 40 * 5], TraversableVerdict::kUnseen);
  EXPECT_EQ(t.plan[5 + 40 * 15], TraversableVerdict::kFalseTraversable);
}

TEST(Traversable, RejectsBadRobots) {
  const GridSpec s = room_spec();
  const auto expect_key = [&](RobotParams r, const std::string& key) {
    try {
      r.validate(s, 0.0);
      ADD_FAILURE() << "no error for " << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), key);
    }
  };
  RobotParams r = small_robot();
  r.radius_m = -0.1;
  expect_key(r, "--robot-radius");
  r.radius_m = 0.75;  // the grid is 1.5 m wide
  expect_key(r, "--robot-radius");
  r = small_robot();
  r.height_m = 0.02;  // not above the clearance
  expect_key(r, "--robot-height");
  r.height_m = 0.024;  // above the clearance, but below layer 1's centre
  expect_key(r, "--robot-height");
  r.height_m = 0.8;  // above the grid's top at 0.75 m
  expect_key(r, "--robot-height");
  r.height_m = std::nan("");
  expect_key(r, "--robot-height");
  r = small_robot();
  r.clearance_m = -0.01;
  expect_key(r, "--robot-clearance");
  r = small_robot();
  r.height_m = 0.75;  // exactly the top
  EXPECT_NO_THROW(r.validate(s, 0.0));
}

TEST(Traversable, PictureHasOneColourPerVerdict) {
  auto truth = room_truth();
  const auto evidence = test::evidence_of(truth);
  add_box(truth, CellIndex(15, 10, 1), CellIndex(19, 13, 4));
  const TraversableScore t = score_of(truth, evidence);
  const ImageU8 image = traversable_picture(t, truth.spec(), 2);
  ASSERT_EQ(image.width, 80);
  ASSERT_EQ(image.height, 60);
  const auto colour_at = [&](int i, int j) {  // y up: row 0 is the top column
    const int x = 2 * i, y = 2 * (29 - j);
    return std::array<std::uint8_t, 3>{image.at(x, y, 0), image.at(x, y, 1), image.at(x, y, 2)};
  };
  EXPECT_EQ(colour_at(13, 10), traversable_colour(TraversableVerdict::kFalseTraversable));
  EXPECT_EQ(colour_at(5, 5), traversable_colour(TraversableVerdict::kCalled));
  EXPECT_EQ(colour_at(0, 0), traversable_colour(TraversableVerdict::kNotTraversable));
  for (int a = 0; a < kTraversableVerdictCount; ++a)
    for (int b = a + 1; b < kTraversableVerdictCount; ++b)
      EXPECT_NE(traversable_colour(TraversableVerdict(a)),
                traversable_colour(TraversableVerdict(b)));
}

}  // namespace
}  // namespace evg::metrics
