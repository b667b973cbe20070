#include <gtest/gtest.h>

#include <cmath>

#include "evg/core/error.hpp"
#include "evg/io/pose_noise_spec.hpp"
#include "evg/sim/pose_noise.hpp"

namespace evg::sim {
namespace {

constexpr double kDeg = 3.141592653589793 / 180.0;

std::vector<PlannedView> long_traverse(int stops, int headings) {
  TraverseParams t;
  t.stops = stops;
  t.headings = headings;
  t.spacing_m = 0.1;
  return plan_views(t, 0.0, {make_pose(Vec3(1, 1, 2), 0.2, 1.0)});
}

double sample_sigma(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

TEST(PoseNoiseSpec, ParsesTermsWithUnits) {
  const auto n = io::parse_pose_noise("jitter=0.01m,0.5deg,drift=2mm,0.1deg");
  EXPECT_DOUBLE_EQ(n.jitter_m, 0.01);
  EXPECT_NEAR(n.jitter_rad, 0.5 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(n.drift_m_per_stop, 0.002);
  EXPECT_NEAR(n.drift_rad_per_stop, 0.1 * kDeg, 1e-15);
  const auto only = io::parse_pose_noise("drift=0.2deg");
  EXPECT_EQ(only.jitter_m, 0.0);
  EXPECT_NEAR(only.drift_rad_per_stop, 0.2 * kDeg, 1e-15);
  EXPECT_FALSE(io::parse_pose_noise("none").any());
}

TEST(PoseNoiseSpec, FormatReadsBack) {
  const auto n = io::parse_pose_noise("jitter=1cm,0.5deg,drift=0.003m");
  const auto r = io::parse_pose_noise(io::format_pose_noise(n));
  EXPECT_DOUBLE_EQ(r.jitter_m, n.jitter_m);
  EXPECT_DOUBLE_EQ(r.jitter_rad, n.jitter_rad);
  EXPECT_DOUBLE_EQ(r.drift_m_per_stop, n.drift_m_per_stop);
  EXPECT_EQ(r.drift_rad_per_stop, 0.0);
}

TEST(PoseNoiseSpec, BadSpecsAreNamed) {
  const char* bad[] = {"jitter=0.01",   "jitter=0.01m,0.02m", "wobble=1m", "0.01m",
                       "jitter=-1m",    "jitter=abc",         "jitter=",   "",
                       "jitter=0.01m,", "drift=3rad",         "jitter=1km"};
  for (const char* spec : bad) {
    try {
      (void)io::parse_pose_noise(spec);
      ADD_FAILURE() << "accepted '" << spec << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "--pose-noise") << spec;
    }
  }
  try {
    (void)io::parse_pose_noise("wobble=1m");
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "wobble");
    EXPECT_NE(std::string(e.what()).find("wobble=1m"), std::string::npos);
  }
}

TEST(PoseNoiseModel, ZeroNoiseReproducesTheTruth) {
  const auto views = long_traverse(5, 4);
  const auto reported = reported_poses(views, {}, 42);
  ASSERT_EQ(reported.size(), views.size());
  for (std::size_t i = 0; i < views.size(); ++i)
    EXPECT_TRUE(reported[i].isApprox(views[i].T_world_rig, 1e-15)) << i;
}

TEST(PoseNoiseModel, JitterHasTheStatedSigmaPerAxis) {
  const auto views = long_traverse(1000, 4);
  io::PoseNoise n;
  n.jitter_m = 0.01;
  n.jitter_rad = 0.5 * kDeg;
  const auto reported = reported_poses(views, n, 7);
  std::vector<double> dt[3], dr[3];
  for (std::size_t i = 0; i + 1 < views.size(); ++i) {            // the last view is overhead
    const Pose D = views[i].T_world_rig.inverse() * reported[i];  // error in the rig frame
    const Eigen::AngleAxisd aa(D.linear());
    const Vec3 rv = aa.angle() * aa.axis();
    for (int a = 0; a < 3; ++a) {
      dt[a].push_back(D.translation()[a]);
      dr[a].push_back(rv[a]);
    }
  }
  for (int a = 0; a < 3; ++a) {  // 4000 samples: the sample sigma is within ~2.2% at 2 sigma
    EXPECT_NEAR(sample_sigma(dt[a]), 0.01, 0.0006) << a;
    EXPECT_NEAR(sample_sigma(dr[a]), 0.5 * kDeg, 0.06 * kDeg) << a;
  }
  EXPECT_TRUE(reported.back().isApprox(views.back().T_world_rig, 1e-15));  // overhead exact
}

TEST(PoseNoiseModel, DriftIsAPlanarRandomWalkSharedByAStop) {
  const int stops = 3000;
  const auto views = long_traverse(stops, 2);
  io::PoseNoise n;
  n.drift_m_per_stop = 0.002;
  n.drift_rad_per_stop = 0.1 * kDeg;
  const auto reported = reported_poses(views, n, 9);
  auto error_at = [&](std::size_t i) {
    const Vec3 dt = reported[i].translation() - views[i].T_world_rig.translation();
    const Mat3 dR = reported[i].linear() * views[i].T_world_rig.linear().transpose();
    return std::make_pair(dt, std::atan2(dR(1, 0), dR(0, 0)));
  };
  EXPECT_LT(error_at(0).first.norm(), 1e-15);  // the walk starts at the first stop
  std::vector<double> step_x, step_y, step_yaw;
  for (int s = 1; s < stops; ++s) {
    const auto a = error_at(2 * (s - 1)), b = error_at(2 * s);
    const auto b2 = error_at(2 * s + 1);
    EXPECT_LT((b.first - b2.first).norm(), 1e-12);  // both headings share the stop's drift
    EXPECT_NEAR(b.first.z(), 0.0, 1e-12);           // planar
    step_x.push_back(b.first.x() - a.first.x());
    step_y.push_back(b.first.y() - a.first.y());
    step_yaw.push_back(b.second - a.second);
  }
  EXPECT_NEAR(sample_sigma(step_x), 0.002, 0.00012);
  EXPECT_NEAR(sample_sigma(step_y), 0.002, 0.00012);
  EXPECT_NEAR(sample_sigma(step_yaw), 0.1 * kDeg, 0.006 * kDeg);
}

TEST(PoseNoiseModel, AStopErrorIsSharedByItsViewsAndIndependentBetweenStops) {
  const int stops = 2000;
  const auto views = long_traverse(stops, 3);
  const auto n = io::parse_pose_noise("stop=2cm,1deg");
  const auto reported = reported_poses(views, n, 11);
  // The world-frame error of a view: shift, and the rotation about the rig's own centre.
  auto error_at = [&](std::size_t i) {
    const Vec3 dt = reported[i].translation() - views[i].T_world_rig.translation();
    const Eigen::AngleAxisd aa(reported[i].linear() * views[i].T_world_rig.linear().transpose());
    return std::make_pair(dt, Vec3(aa.angle() * aa.axis()));
  };
  std::vector<double> dt[3], dr[3];
  for (int s = 0; s < stops; ++s) {
    const auto a = error_at(3 * s);
    for (int h = 1; h < 3; ++h) {  // the stop's other headings share its error exactly
      const auto b = error_at(3 * s + h);
      EXPECT_LT((a.first - b.first).norm(), 1e-12);
      EXPECT_LT((a.second - b.second).norm(), 1e-12);
    }
    for (int k = 0; k < 3; ++k) {
      dt[k].push_back(a.first[k]);
      dr[k].push_back(a.second[k]);
    }
  }
  for (int k = 0; k < 3; ++k) {  // 2000 stops: the sample sigma is within ~3.2% at 2 sigma
    EXPECT_NEAR(sample_sigma(dt[k]), 0.02, 0.0008) << k;
    EXPECT_NEAR(sample_sigma(dr[k]), 1.0 * kDeg, 0.04 * kDeg) << k;
  }
  // It does not accumulate: neighbouring stops' errors are uncorrelated.
  double c = 0;
  for (int s = 1; s < stops; ++s) c += dt[0][std::size_t(s)] * dt[0][std::size_t(s - 1)];
  EXPECT_LT(std::abs(c / (stops - 1)), 0.1 * 0.02 * 0.02);
  const auto r = io::parse_pose_noise(io::format_pose_noise(n));
  EXPECT_DOUBLE_EQ(r.stop_m, 0.02);
  EXPECT_DOUBLE_EQ(r.stop_rad, 1.0 * kDeg);
}

TEST(PoseNoiseModel, SameSeedSameNoiseOtherSeedOther) {
  const auto views = long_traverse(10, 4);
  const auto n = io::parse_pose_noise("jitter=0.01m,0.5deg,drift=0.002m,0.1deg");
  const auto a = reported_poses(views, n, 1), b = reported_poses(views, n, 1);
  const auto c = reported_poses(views, n, 2);
  for (std::size_t i = 0; i < 40; ++i) {
    EXPECT_EQ(a[i].matrix(), b[i].matrix());
    EXPECT_FALSE(a[i].isApprox(c[i], 1e-9));
  }
}

}  // namespace
}  // namespace evg::sim
