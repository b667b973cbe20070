// Scores of grids whose answers are known by construction.
#include "evg/metrics/grid_score.hpp"

#include <gtest/gtest.h>

#include <random>

#include "evg/core/error.hpp"
#include "score_fixture.hpp"

namespace evg::metrics {
namespace {

using test::evidence_of;
using test::small_spec;
using test::wall_truth;

GridScore score_of(const DenseGrid<float>& evidence, const DenseGrid<std::uint8_t>& truth,
                   const ScoreParams& params = {}) {
  return score_classes(classify(evidence, params.thresholds), truth, 0.0, params);
}

const BandScore& band(const GridScore& s, const std::string& name) {
  for (const auto& b : s.bands)
    if (b.name == name) return b;
  throw std::runtime_error("no band " + name);
}

TEST(GridScore, TheTruthItselfIsPerfect) {
  const auto truth = wall_truth();
  const GridScore s = score_of(evidence_of(truth), truth);
  ASSERT_EQ(s.bands.size(), 4u);
  for (const BandScore& b : s.bands) {
    SCOPED_TRACE(b.name);
    const CellCounts& c = b.counts;
    if (b.name == "eye") {  // the grid ends at 0.55 m: nothing to score, all undefined
      EXPECT_EQ(c.observed(), 0u);
      EXPECT_FALSE(occupied_precision(c) || occupied_f1(c) || unknown_fraction(c));
      EXPECT_FALSE(b.accuracy.mean_m);
      continue;
    }
    EXPECT_EQ(*occupied_precision(c), 1.0);
    EXPECT_EQ(*occupied_recall(c), 1.0);
    EXPECT_EQ(*occupied_f1(c), 1.0);
    EXPECT_EQ(*occupied_f1_tol1(c), 1.0);
    EXPECT_EQ(*occupied_iou(c), 1.0);
    EXPECT_EQ(*empty_precision(c), 1.0);
    EXPECT_EQ(*empty_recall(c), 1.0);
    EXPECT_EQ(*unknown_fraction(c), 0.0);
    EXPECT_EQ(*false_free_rate(c), 0.0);
    EXPECT_EQ(*b.accuracy.mean_m, 0.0);
    EXPECT_EQ(*b.accuracy.p95_m, 0.0);
    EXPECT_EQ(*b.completeness.max_m, 0.0);
  }
  EXPECT_EQ(band(s, "all").counts.truly_occupied(), 16u * 12u);
  EXPECT_EQ(band(s, "all").counts.observed(), small_spec().cell_count());
}

TEST(GridScore, ShiftedByOneCellFailsExactlyButHoldsWithinOne) {
  const auto truth = wall_truth();
  const GridScore s = score_of(evidence_of(wall_truth(small_spec(), 11)), truth);
  const BandScore& all = band(s, "all");
  EXPECT_EQ(*occupied_precision(all.counts), 0.0);
  EXPECT_EQ(*occupied_recall(all.counts), 0.0);
  EXPECT_EQ(*occupied_f1(all.counts), 0.0);
  EXPECT_EQ(*occupied_f1_tol1(all.counts), 1.0);
  EXPECT_EQ(*false_free_rate(all.counts), 1.0);  // the true wall was called empty
  EXPECT_DOUBLE_EQ(*all.accuracy.mean_m, 0.05);
  EXPECT_DOUBLE_EQ(*all.accuracy.p95_m, 0.05);
  EXPECT_DOUBLE_EQ(*all.completeness.median_m, 0.05);
}

TEST(GridScore, ShiftedByTwoCellsFailsEvenWithinOne) {
  const auto truth = wall_truth();
  const GridScore s = score_of(evidence_of(wall_truth(small_spec(), 12)), truth);
  EXPECT_EQ(*occupied_f1_tol1(band(s, "all").counts), 0.0);
  EXPECT_DOUBLE_EQ(*band(s, "all").accuracy.mean_m, 0.10);
}

TEST(GridScore, ThinnedKeepsPrecisionAndLosesRecall) {
  const auto truth = wall_truth();
  auto evidence = evidence_of(truth);
  std::size_t dropped = 0;
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 16; ++j)
      if ((j + k) % 2) evidence.at(CellIndex(10, j, k)) = -2.0f, ++dropped;
  const BandScore all = band(score_of(evidence, truth), "all");
  EXPECT_EQ(*occupied_precision(all.counts), 1.0);
  EXPECT_DOUBLE_EQ(*occupied_recall(all.counts), 0.5);
  EXPECT_DOUBLE_EQ(*occupied_f1(all.counts), 2.0 / 3.0);
  EXPECT_EQ(*occupied_f1_tol1(all.counts), 1.0);  // every dropped cell has a kept neighbour
  EXPECT_DOUBLE_EQ(*false_free_rate(all.counts), 0.5);
  EXPECT_EQ(*all.accuracy.max_m, 0.0);
  EXPECT_DOUBLE_EQ(*all.completeness.mean_m, 0.05 * dropped / (16.0 * 12.0));
  EXPECT_DOUBLE_EQ(*all.completeness.median_m, 0.0);  // half at 0, nearest rank 96 of 192
  EXPECT_DOUBLE_EQ(*all.completeness.p95_m, 0.05);
}

TEST(GridScore, HoleIsUnknownNotFreeAndFarCellsAreFar) {
  const auto truth = wall_truth();
  auto evidence = evidence_of(truth);
  for (int k = 3; k < 8; ++k)
    for (int j = 5; j < 10; ++j) evidence.at(CellIndex(10, j, k)) = 0.0f;  // 5 x 5 hole
  const BandScore all = band(score_of(evidence, truth), "all");
  EXPECT_EQ(all.counts.occupied_called_unknown, 25u);
  EXPECT_EQ(*false_free_rate(all.counts), 0.0);
  EXPECT_DOUBLE_EQ(*unknown_fraction(all.counts), 25.0 / small_spec().cell_count());
  EXPECT_DOUBLE_EQ(*occupied_recall(all.counts), 1.0 - 25.0 / 192.0);
  EXPECT_DOUBLE_EQ(*all.completeness.max_m, 0.15);       // the centre is 3 cells from the rim
  EXPECT_EQ(all.counts.true_near_predicted, 192u - 9u);  // the inner 3 x 3 is 2+ cells away
}

TEST(GridScore, AllUnknownHasUndefinedPrecisionAndFullUnknownFraction) {
  const auto truth = wall_truth();
  const BandScore all = band(score_of(DenseGrid<float>(truth.spec(), 0.0f), truth), "all");
  EXPECT_FALSE(occupied_precision(all.counts));
  EXPECT_EQ(*occupied_recall(all.counts), 0.0);
  EXPECT_EQ(*occupied_f1(all.counts), 0.0);
  EXPECT_EQ(*occupied_f1_tol1(all.counts), 0.0);
  EXPECT_EQ(*occupied_iou(all.counts), 0.0);
  EXPECT_FALSE(empty_precision(all.counts));
  EXPECT_EQ(*empty_recall(all.counts), 0.0);
  EXPECT_EQ(*unknown_fraction(all.counts), 1.0);
  EXPECT_EQ(*false_free_rate(all.counts), 0.0);
  EXPECT_EQ(all.accuracy.count, 0u);
  EXPECT_FALSE(all.accuracy.mean_m);
  EXPECT_EQ(all.completeness.count, 192u);
  EXPECT_FALSE(all.completeness.mean_m);  // nothing predicted to measure to
}

TEST(GridScore, EmptyTruthLeavesOccupiedRatiosUndefined) {
  const DenseGrid<std::uint8_t> truth(small_spec(), kTruthObserved);
  auto evidence = evidence_of(truth);
  evidence.at(CellIndex(3, 3, 3)) = 4.0f;  // one false occupied cell
  const BandScore all = band(score_of(evidence, truth), "all");
  EXPECT_EQ(*occupied_precision(all.counts), 0.0);
  EXPECT_FALSE(occupied_recall(all.counts));
  EXPECT_EQ(*occupied_f1(all.counts), 0.0);
  EXPECT_FALSE(false_free_rate(all.counts));
  EXPECT_EQ(all.counts.free_called_occupied, 1u);
  EXPECT_EQ(all.accuracy.count, 1u);
  EXPECT_FALSE(all.accuracy.mean_m);  // no true cell to measure to
  EXPECT_DOUBLE_EQ(*empty_recall(all.counts), 1.0 - 1.0 / small_spec().cell_count());
}

TEST(GridScore, UnobservedCellsAreNotScored) {
  auto truth = wall_truth();
  auto evidence = evidence_of(truth);
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 16; ++j) {
      truth.at(CellIndex(10, j, k)) &= std::uint8_t(~kTruthObserved);
      truth.at(CellIndex(2, j, k)) &= std::uint8_t(~kTruthObserved);
      evidence.at(CellIndex(10, j, k)) = -3.0f;  // wrong, but unseen
      evidence.at(CellIndex(2, j, k)) = 3.0f;
    }
  const BandScore all = band(score_of(evidence, truth), "all");
  EXPECT_EQ(all.counts.observed(), small_spec().cell_count() - 2 * 192);
  EXPECT_EQ(all.counts.truly_occupied(), 0u);
  EXPECT_EQ(all.counts.free_called_occupied, 0u);
}

TEST(GridScore, BandsSplitByHeightAboveTheFloor) {
  // Occupied cells in layers 1 (0.025 m: mouse), 5 (0.225 m: knee) and 11 (0.525 m: knee).
  DenseGrid<std::uint8_t> truth(small_spec(), kTruthObserved);
  for (int k : {1, 5, 11}) truth.at(CellIndex(4, 4, k)) |= kTruthOccupied;
  const GridScore s = score_of(evidence_of(truth), truth);
  EXPECT_EQ(band(s, "mouse").counts.truly_occupied(), 1u);
  EXPECT_EQ(band(s, "knee").counts.truly_occupied(), 2u);
  EXPECT_EQ(band(s, "eye").counts.observed(), 0u);  // the grid ends at 0.55 m
  EXPECT_FALSE(occupied_recall(band(s, "eye").counts));
  EXPECT_EQ(band(s, "mouse").counts.observed(), 3u * 20 * 16);             // layers 1..3
  EXPECT_EQ(band(s, "all").counts.observed(), small_spec().cell_count());  // layer 0 too

  ScoreParams custom;
  custom.bands = {{"low", 0.0, 0.1}, {"high", 0.1, 1.0}};
  const GridScore c = score_of(evidence_of(truth), truth, custom);
  ASSERT_EQ(c.bands.size(), 3u);
  EXPECT_EQ(band(c, "low").counts.truly_occupied(), 1u);
  EXPECT_EQ(band(c, "high").counts.truly_occupied(), 2u);
}

TEST(GridScore, WithinOneCellMatchesABruteForceNeighbourhoodSearch) {
  const GridSpec spec = small_spec();
  DenseGrid<std::uint8_t> truth(spec, kTruthObserved);
  DenseGrid<float> evidence(spec, -1.0f);
  std::mt19937 rng(7);
  std::bernoulli_distribution occupied(0.04), predicted(0.05);
  for (std::size_t n = 0; n < truth.size(); ++n) {
    if (occupied(rng)) truth[n] |= kTruthOccupied;
    if (predicted(rng)) evidence[n] = 1.0f;
  }
  const auto near = [&](const CellIndex& c, auto&& is_set) {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const CellIndex q = c + CellIndex(dx, dy, dz);
          if (spec.contains(q) && is_set(spec.linear(q))) return true;
        }
    return false;
  };
  std::uint64_t predicted_near = 0, true_near = 0;
  for (std::size_t n = 0; n < truth.size(); ++n) {
    const CellIndex c = spec.cell_of_linear(n);
    if (evidence[n] > 0.5f) predicted_near += near(c, [&](std::size_t m) { return truth[m] & 1; });
    if (truth[n] & 1) true_near += near(c, [&](std::size_t m) { return evidence[m] > 0.5f; });
  }
  const CellCounts c = band(score_of(evidence, truth), "all").counts;
  EXPECT_EQ(c.predicted_near_true, predicted_near);
  EXPECT_EQ(c.true_near_predicted, true_near);
  EXPECT_GT(predicted_near, 0u);
  EXPECT_LT(predicted_near, c.predicted_occupied());
}

TEST(GridScore, ThresholdsDecideTheClasses) {
  const auto truth = wall_truth();
  DenseGrid<float> evidence(truth.spec(), -0.3f);
  for (std::size_t n = 0; n < truth.size(); ++n)
    if (truth[n] & kTruthOccupied) evidence[n] = 0.3f;
  EXPECT_EQ(*unknown_fraction(band(score_of(evidence, truth), "all").counts), 1.0);
  ScoreParams narrow;
  narrow.thresholds = Thresholds{0.2f, -0.2f};
  EXPECT_EQ(*occupied_f1(band(score_of(evidence, truth, narrow), "all").counts), 1.0);
}

TEST(GridScore, DifferentShapesAreAShapeError) {
  const auto truth = wall_truth();
  GridSpec other = small_spec();
  other.dims.x() = 21;
  EXPECT_THROW(score_of(DenseGrid<float>(other, 0.0f), truth), ShapeError);
}

TEST(GridScore, BadBandsAreInputErrors) {
  ScoreParams p;
  p.bands = {{"knee", 0.5, 0.2}};
  EXPECT_THROW(p.validate(), InputError);
  p.bands = {{"all", 0.0, 0.2}};
  EXPECT_THROW(p.validate(), InputError);
  p.bands = {{"a/b", 0.0, 0.2}};
  EXPECT_THROW(p.validate(), InputError);
}

}  // namespace
}  // namespace evg::metrics
