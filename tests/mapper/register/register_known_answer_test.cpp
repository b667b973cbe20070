// A grid registered against a rigidly moved copy of itself recovers the move: the scene's
// evidence is evaluated analytically in both grids, so the answer is known exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "evg/register/register.hpp"
#include "evg/testing/evidence_grid_synthetic.hpp"

namespace {

using evg::Pose;
using evg::Vec3;
using evg::mapper::RegisterParams;
using evg::mapper::RegisterResult;
using evg::test::Box;

std::vector<Box> room() { return evg::test::corner_room(); }
Pose the_move() { return evg::test::corner_room_move(); }

TEST(RegisterKnownAnswer, RecoversAFiveCentimetreThreeDegreeMoveWithinTwoMillimetres) {
  const Pose move = the_move();
  const Vec3 seen(1.25, 1.25, 0.3);
  const auto partial =
      evg::test::evidence_grid(evg::test::small_room_spec(), room(), Pose::Identity(), seen, 1.1);
  const auto working = evg::test::evidence_grid(evg::test::small_room_spec(), room(), move);
  const RegisterResult r =
      evg::mapper::register_grids(partial, working, Pose::Identity(), RegisterParams{});
  const auto cells = evg::mapper::occupied_cells_within(partial, seen, 5.0);
  ASSERT_GT(cells.size(), 1000u);
  const double before = evg::mapper::worst_displacement(Pose::Identity(), move, cells);
  const double worst = evg::mapper::worst_displacement(r.T_working_partial, move, cells);
  EXPECT_GT(before, 0.08);
  EXPECT_LT(worst, 0.002) << "iterations " << r.iterations << ", translation error "
                          << (r.T_working_partial.translation() - move.translation()).norm();
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.weak.empty()) << r.weak.front().name;
}

// A map of many views holds the same surfaces at several times the evidence of one stop's.
evg::DenseGrid<float> times(const evg::DenseGrid<float>& grid, float k) {
  evg::DenseGrid<float> out = grid.clone();
  for (std::size_t i = 0; i < out.size(); ++i) out[i] *= k;
  return out;
}

TEST(RegisterKnownAnswer, AWorkingMapOfEightTimesTheEvidenceStillGivesTheMove) {
  const Pose move = the_move();
  const Vec3 seen(1.25, 1.25, 0.3);
  const auto partial =
      evg::test::evidence_grid(evg::test::small_room_spec(), room(), Pose::Identity(), seen, 1.1);
  const auto working =
      times(evg::test::evidence_grid(evg::test::small_room_spec(), room(), move), 8.0f);
  const auto cells = evg::mapper::occupied_cells_within(partial, seen, 5.0);
  RegisterParams normalised;
  const RegisterResult r =
      evg::mapper::register_grids(partial, working, Pose::Identity(), normalised);
  EXPECT_LT(evg::mapper::worst_displacement(r.T_working_partial, move, cells), 0.002);
  // Without the normalisation the saturated working map pulls the samples off the surfaces.
  RegisterParams raw;
  raw.normalised_log_odds = 0;
  const RegisterResult biased =
      evg::mapper::register_grids(partial, working, Pose::Identity(), raw);
  EXPECT_GT(evg::mapper::worst_displacement(biased.T_working_partial, move, cells), 0.004)
      << "normalised: " << evg::mapper::worst_displacement(r.T_working_partial, move, cells);
}

TEST(RegisterKnownAnswer, ScalingTheWorkingMapsEvidenceChangesNothing) {
  const auto partial = evg::test::evidence_grid(evg::test::small_room_spec(), room(),
                                                Pose::Identity(), {1.25, 1.25, 0.3}, 1.1);
  const auto working = evg::test::evidence_grid(evg::test::small_room_spec(), room(), the_move());
  const RegisterParams p;
  const RegisterResult a = evg::mapper::register_grids(partial, working, Pose::Identity(), p);
  for (float k : {0.5f, 3.0f}) {
    const RegisterResult b =
        evg::mapper::register_grids(partial, times(working, k), Pose::Identity(), p);
    EXPECT_LT((a.T_working_partial.matrix() - b.T_working_partial.matrix()).norm(), 1e-5) << k;
  }
}

TEST(RegisterKnownAnswer, TheIdentityStaysPut) {
  const auto grid =
      evg::test::evidence_grid(evg::test::small_room_spec(), room(), Pose::Identity());
  const RegisterResult r =
      evg::mapper::register_grids(grid, grid, Pose::Identity(), RegisterParams{});
  const auto cells = evg::mapper::occupied_cells_within(grid, {1.25, 1.25, 0.3}, 5.0);
  EXPECT_LT(evg::mapper::worst_displacement(r.T_working_partial, Pose::Identity(), cells), 5e-4);
  EXPECT_TRUE(r.converged);
}

TEST(RegisterKnownAnswer, TheInformationIsSymmetricAndTheCovarianceItsScaledInverse) {
  const auto partial =
      evg::test::evidence_grid(evg::test::small_room_spec(), room(), Pose::Identity());
  const auto working = evg::test::evidence_grid(evg::test::small_room_spec(), room(), the_move());
  const RegisterResult r =
      evg::mapper::register_grids(partial, working, Pose::Identity(), RegisterParams{});
  EXPECT_LT((r.information - r.information.transpose()).norm(), 1e-9 * r.information.norm());
  const evg::mapper::Mat6 product = r.information * r.covariance;
  // information * covariance = residual variance * identity.
  const double variance = product.trace() / 6;
  EXPECT_GT(variance, 0);
  EXPECT_LT((product - variance * evg::mapper::Mat6::Identity()).norm(), 1e-6 * variance);
}

TEST(SelectSamples, TakesSurfaceCellsSeenFromFreeSpaceAndSpreadsThem) {
  const auto grid =
      evg::test::evidence_grid(evg::test::small_room_spec(), room(), Pose::Identity());
  RegisterParams p;
  p.samples = 2000;
  const std::vector<Vec3> s = evg::mapper::select_samples(grid, p);
  ASSERT_EQ(s.size(), 2000u);
  const evg::GridSpec& spec = grid.spec();
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (const Vec3& c : s) {
    const evg::CellIndex cell = spec.cell_of(c);
    EXPECT_GT(grid.at(cell), p.occupied_log_odds);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  // The occupied cells span the floor (0..2.56 m in x and y): so do the samples.
  EXPECT_LT(lo.x(), 0.15);
  EXPECT_LT(lo.y(), 0.15);
  EXPECT_GT(hi.x(), 2.4);
  EXPECT_GT(hi.y(), 2.4);
  EXPECT_GT(hi.z(), 0.45);  // the walls' tops are sampled too
  // Same grid, same samples.
  EXPECT_EQ(evg::mapper::select_samples(grid, p), s);
}

}  // namespace
