// A symmetric corridor (two parallel walls running the whole grid, and a floor) cannot fix
// the translation along its axis: the result says so, and only that.
#include <gtest/gtest.h>

#include "evg/register/register.hpp"
#include "evg/testing/evidence_grid_synthetic.hpp"

namespace {

using evg::Pose;
using evg::Vec3;

TEST(CorridorWeak, TheAlongAxisTranslationIsReportedWeak) {
  evg::GridSpec spec;
  spec.dims = {128, 64, 32};
  spec.cell_size = 0.04;
  spec.origin = {0.0, 0.0, -0.08};
  const std::vector<evg::test::Box> corridor = {{{-10, -10, -1}, {20, 20, 0}},
                                                {{-10, 0.4, 0}, {20, 0.5, 1.1}},
                                                {{-10, 2.1, 0}, {20, 2.2, 1.1}}};
  const auto partial =
      evg::test::evidence_grid(spec, corridor, Pose::Identity(), {2.5, 1.3, 0.5}, 2.0);
  const auto working = evg::test::evidence_grid(spec, corridor, Pose::Identity());
  const evg::mapper::RegisterResult r = evg::mapper::register_grids(
      partial, working, evg::make_pose(Vec3(0.01, 0.01, 0.0), 0.01), {});
  ASSERT_EQ(r.weak.size(), 1u);
  EXPECT_EQ(r.weak[0].name, "x");
  EXPECT_GT(std::abs(r.weak[0].axis[0]), 0.95);
  EXPECT_LT(r.weak[0].ratio, evg::mapper::RegisterParams{}.weak_fraction);
  // The directions it can fix, it fixes: y, z and the three rotations.
  const Pose T = r.T_working_partial;
  EXPECT_NEAR(T.translation().y(), 0.0, 2e-3);
  EXPECT_NEAR(T.translation().z(), 0.0, 2e-3);
  EXPECT_LT(evg::rotation_angle(T.linear()), 1e-3);
  // The covariance is largest along x.
  int largest = 0;
  r.covariance.diagonal().head<3>().maxCoeff(&largest);
  EXPECT_EQ(largest, 0);
}

}  // namespace
