// Regression detection against a stored score JSON.
#include "evg/metrics/baseline.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "evg/core/error.hpp"
#include "evg/metrics/score_json.hpp"
#include "evg/metrics/score_report.hpp"
#include "evg/test/temp_dir.hpp"
#include "score_fixture.hpp"

namespace evg::metrics {
namespace {

using test::evidence_of;
using test::wall_truth;

/// The wall, with `dropped` of its 192 cells called unknown.
GridScore wall_score(int dropped) {
  const auto truth = wall_truth();
  auto evidence = evidence_of(truth);
  for (int n = 0; n < dropped; ++n) evidence.at(CellIndex(10, n % 16, n / 16)) = 0.0f;
  return score_classes(classify(evidence, {}), truth, 0.0, ScoreParams{});
}

std::string stored(const evg::test::TempDir& tmp, const GridScore& s) {
  write_score_json(tmp.file("baseline.json"), s);
  return tmp.file("baseline.json");
}

const MetricComparison* find(const std::vector<MetricComparison>& v, const std::string& band,
                             const std::string& metric) {
  for (const auto& m : v)
    if (m.band == band && m.metric == metric) return &m;
  return nullptr;
}

TEST(Baseline, SameScoreIsNoRegression) {
  evg::test::TempDir tmp;
  const auto c = compare_to_baseline(wall_score(10), stored(tmp, wall_score(10)), {});
  EXPECT_FALSE(c.regressed());
  EXPECT_TRUE(c.with(Change::kBetter).empty());
  EXPECT_TRUE(c.warnings.empty());
  EXPECT_GE(c.metrics.size(), 4u * 19u);  // 13 ratios + 6 distance statistics per band
}

TEST(Baseline, WorseBeyondToleranceIsARegressionWithItsSize) {
  evg::test::TempDir tmp;
  const auto c = compare_to_baseline(wall_score(20), stored(tmp, wall_score(0)), {});
  ASSERT_TRUE(c.regressed());
  const auto worse = c.with(Change::kWorse);
  const MetricComparison* recall = find(worse, "all", "occupied_recall");
  ASSERT_NE(recall, nullptr);
  EXPECT_DOUBLE_EQ(*recall->baseline, 1.0);
  EXPECT_DOUBLE_EQ(*recall->current, 1.0 - 20.0 / 192.0);
  EXPECT_NE(find(worse, "all", "unknown_fraction"), nullptr);
  EXPECT_EQ(find(worse, "all", "occupied_precision"), nullptr);  // still 1
  const std::string report = format_baseline_report(c, "baseline.json");
  EXPECT_NE(report.find("all occupied_recall: 1 -> 0.895833 (-0.104167"), std::string::npos)
      << report;
}

TEST(Baseline, WithinTolerancePasses) {
  evg::test::TempDir tmp;
  // One more unknown cell of 192 moves recall by 0.0052: inside a 0.01 tolerance.
  Tolerances loose;
  loose.ratio = 0.01;
  loose.distance_m = 0.05;
  EXPECT_FALSE(compare_to_baseline(wall_score(1), stored(tmp, wall_score(0)), loose).regressed());
  EXPECT_TRUE(compare_to_baseline(wall_score(1), stored(tmp, wall_score(0)), {}).regressed());
}

TEST(Baseline, PerMetricToleranceOverridesTheKind) {
  evg::test::TempDir tmp;
  Tolerances t;
  t.ratio = 1.0;
  t.set_from_text("occupied_recall=0.001");
  const auto c = compare_to_baseline(wall_score(5), stored(tmp, wall_score(0)), t);
  const auto worse = c.with(Change::kWorse);
  EXPECT_NE(find(worse, "all", "occupied_recall"), nullptr);
  EXPECT_EQ(find(worse, "all", "unknown_fraction"), nullptr);
}

TEST(Baseline, ImprovementsAreReported) {
  evg::test::TempDir tmp;
  const auto c = compare_to_baseline(wall_score(0), stored(tmp, wall_score(30)), {});
  EXPECT_FALSE(c.regressed());
  EXPECT_NE(find(c.with(Change::kBetter), "all", "occupied_recall"), nullptr);
  EXPECT_NE(find(c.with(Change::kBetter), "mouse", "completeness_m.p95"), nullptr);
}

TEST(Baseline, BecomingUndefinedIsWorse) {
  evg::test::TempDir tmp;
  const auto truth = wall_truth();
  const GridScore unknown =
      score_classes(classify(DenseGrid<float>(truth.spec(), 0.0f), {}), truth, 0.0, {});
  const auto c = compare_to_baseline(unknown, stored(tmp, wall_score(0)), {});
  const auto worse = c.with(Change::kWorse);  // kept: p points into it
  const MetricComparison* p = find(worse, "all", "occupied_precision");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->note, "now undefined");
}

TEST(Baseline, AnotherTruthIsAWarning) {
  evg::test::TempDir tmp;
  auto two_walls = wall_truth();
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 16; ++j) two_walls.at(CellIndex(4, j, k)) |= kTruthOccupied;
  const GridScore other = score_classes(classify(evidence_of(two_walls), {}), two_walls, 0.0, {});
  const auto c = compare_to_baseline(other, stored(tmp, wall_score(0)), {});
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("truly_occupied cells 192 then, 384 now"), std::string::npos)
      << c.warnings[0];
}

TEST(Baseline, BadBaselineFilesAreClearErrors) {
  evg::test::TempDir tmp;
  EXPECT_THROW((void)compare_to_baseline(wall_score(0), tmp.file("none.json"), {}), IoError);
  std::ofstream(tmp.file("broken.json")) << "{ \"format\": ";
  EXPECT_THROW((void)compare_to_baseline(wall_score(0), tmp.file("broken.json"), {}), IoError);
  std::ofstream(tmp.file("typed.json"))
      << R"({"format": "evgrid-score", "schema_version": 1, "bands": {"all": 7}})";
  EXPECT_THROW((void)compare_to_baseline(wall_score(0), tmp.file("typed.json"), {}), InputError);
  std::ofstream(tmp.file("other.json")) << R"({"format": "something-else"})";
  try {
    (void)compare_to_baseline(wall_score(0), tmp.file("other.json"), {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), tmp.file("other.json"));
    EXPECT_EQ(e.key(), "format");
  }
}

TEST(Baseline, BadTolerancesAreInputErrors) {
  Tolerances t;
  EXPECT_THROW(t.set_from_text("occupied_f2=0.1"), InputError);
  EXPECT_THROW(t.set_from_text("ratio"), InputError);
  EXPECT_THROW(t.set_from_text("ratio=abc"), InputError);
  EXPECT_THROW(t.set_from_text("ratio=-1"), InputError);
  t.set_from_text("accuracy_m.p95=0.01");
  EXPECT_DOUBLE_EQ(t.per_metric.at("accuracy_m.p95"), 0.01);
}

}  // namespace
}  // namespace evg::metrics
