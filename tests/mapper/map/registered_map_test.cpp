// Mapping from imprecise poses: the rays of a stop whose reported pose is off by a known move
// are registered back onto the map of the stops before it.
#include "evg/map/registered_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "evg/core/error.hpp"

namespace evg::mapper {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Box {
  Vec3 lo, hi;
};

// A closed room (floor, ceiling, four walls) with five boxes, faces at odd offsets in a cell.
std::vector<Box> room() {
  return {{{-1, -1, -1}, {4, 4, 0.003}},          {{-1, -1, 0.907}, {4, 4, 2}},
          {{-1, -1, -1}, {0.113, 4, 2}},          {{2.387, -1, -1}, {4, 4, 2}},
          {{-1, -1, -1}, {4, 0.109, 2}},          {{-1, 2.391, -1}, {4, 4, 2}},
          {{0.61, 0.53, 0}, {0.93, 0.81, 0.41}},  {{1.71, 1.47, 0}, {1.95, 1.93, 0.63}},
          {{0.45, 1.75, 0}, {0.77, 2.07, 0.27}},  {{1.85, 0.35, 0}, {2.07, 0.61, 0.83}},
          {{1.21, 1.11, 0.5}, {1.39, 1.23, 0.71}}};
}

// Nearest hit of a ray with the boxes (slab test); +inf when none.
double hit(const std::vector<Box>& boxes, const Vec3& o, const Vec3& d) {
  double best = INFINITY;
  for (const Box& b : boxes) {
    double t0 = 0, t1 = INFINITY;
    for (int a = 0; a < 3; ++a) {
      const double inv = 1.0 / d[a];
      double lo = (b.lo[a] - o[a]) * inv, hi = (b.hi[a] - o[a]) * inv;
      if (lo > hi) std::swap(lo, hi);
      t0 = std::max(t0, lo);
      t1 = std::min(t1, hi);
    }
    if (t0 <= t1 && t0 > 1e-9) best = std::min(best, t0);
  }
  return best;
}

GridSpec room_grid() {
  GridSpec s;
  s.dims = CellIndex(128, 128, 50);
  s.cell_size = 0.02;
  s.origin = Vec3(0, 0, -0.04);
  return s;
}

std::vector<float> hypotheses() {  // one pixel of disparity apart (f 554 px, b 0.12 m), >= 2 cm
  std::vector<float> r{0.3f};
  while (r.back() < 4.0f) r.push_back(r.back() + std::max(0.02f, r.back() * r.back() / 66.5f));
  return r;
}

// One view from `eye` looking along `yaw`: rays over +-50 degrees of yaw and -45..+25 degrees
// of pitch, each with a match curve that dips at the true range; then moved by `reported`.
ViewRanges view(const Vec3& eye, double yaw, unsigned seed, const Pose& reported,
                const std::vector<Box>& world = room()) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> du(-50 * kDeg, 50 * kDeg), dv(-45 * kDeg, 25 * kDeg),
      chance(100.0, 400.0);
  const std::vector<float> r = hypotheses();
  ViewRanges v;
  v.view_id = "v" + std::to_string(seed);
  for (int n = 0; n < 6000; ++n) {
    const double a = yaw + du(rng), e = dv(rng);
    const Vec3 d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    const double range = hit(world, eye, d);
    RangedFeature f;
    f.camera = n % 3;
    f.origin_world = reported * eye;
    f.direction_world = reported.linear() * d;
    f.ranges = r;
    for (std::size_t k = 0; k < r.size(); ++k) f.costs.push_back(float(chance(rng)));
    const std::size_t k =
        std::size_t(std::min_element(r.begin(), r.end(),
                                     [&](float x, float y) {
                                       return std::abs(x - range) < std::abs(y - range);
                                     }) -
                    r.begin());
    if (std::abs(r[k] - range) > 0.05) continue;  // beyond the hypotheses
    f.costs[k] = 3.0f;
    f.best = int(k);
    v.features.push_back(f);
  }
  return v;
}

// The reported world of a stop off by `error`: the correction that undoes it is `error`.
Pose error_move(const Vec3& about, const Vec3& shift, const Vec3& axis, double angle) {
  Pose R = Pose::Identity();
  R.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return Eigen::Translation3d(about + shift) * R * Eigen::Translation3d(-about);
}

struct Traverse {
  std::vector<ViewRanges> views;
  std::vector<int> stops;
  std::vector<Vec3> eyes;
};

// Four stops of three headings each; stop `off_stop`'s reported poses are off by `off`.
Traverse run(const Pose& off, int off_stop = 2) {
  const Vec3 eyes[4] = {{0.5, 1.3, 0.45}, {1.3, 0.8, 0.45}, {1.5, 1.6, 0.45}, {0.9, 1.9, 0.45}};
  Traverse out;
  for (int s = 0; s < 4; ++s)
    for (int h = 0; h < 3; ++h) {
      const Pose reported_from_true = s == off_stop ? Pose(off.inverse()) : Pose::Identity();
      out.views.push_back(view(eyes[s], 2 * M_PI * h / 3 + 0.3 * s, unsigned(100 + 10 * s + h),
                               reported_from_true));
      out.stops.push_back(s);
    }
  for (const Vec3& e : eyes) out.eyes.push_back(e);
  return out;
}

double worst_within(const Pose& A, const Pose& B, const Vec3& centre, double radius) {
  double worst = 0;
  for (double x = -radius; x <= radius; x += 0.1)
    for (double y = -radius; y <= radius; y += 0.1)
      for (double z = -0.5; z <= 0.5; z += 0.1) {
        const Vec3 p = centre + Vec3(x, y, z);
        worst = std::max(worst, (A * p - B * p).norm());
      }
  return worst;
}

TEST(RegisteredMap, AStopReportedFourCentimetresAndThreeDegreesOffIsMovedBack) {
  const Vec3 eye2(1.5, 1.6, 0.45);
  const Pose off = error_move(eye2, Vec3(0.03, -0.025, 0.01), Vec3(0.3, -0.2, 1.0), 3 * kDeg);
  const Traverse r = run(off);
  const RegisteredMap m = build_registered_map(room_grid(), make_equilateral_rig({}), r.views,
                                               r.stops, SensorModel(), MapOptions(), {});
  ASSERT_EQ(m.stops.size(), 4u);
  EXPECT_FALSE(m.stops[0].registered);
  EXPECT_TRUE(m.stops[0].correction.isApprox(Pose::Identity()));
  const double before = worst_within(Pose::Identity(), off, eye2, 1.0);
  EXPECT_GT(before, 0.06);
  // Stops 1 and 3 were right: they stay near; stop 2 is moved most of the way back. Not to
  // the millimetre even with exact ranges: one stop's evidence and the map of others differ
  // in profile by viewpoint (docs/registration.md), which leaves a bias of about a cell.
  for (int s : {1, 3})
    EXPECT_LT(worst_within(m.stops[std::size_t(s)].correction, Pose::Identity(), r.eyes[s], 1.0),
              0.02)
        << s;
  EXPECT_LT(worst_within(m.stops[2].correction, off, eye2, 1.0), 0.25 * before);
  EXPECT_TRUE(m.stops[2].registered);
  // Stop 3 starts from stop 2's correction (the reported motion since it).
  EXPECT_TRUE(m.stops[3].first_guess.isApprox(m.stops[2].correction));
  ASSERT_EQ(m.corrected.size(), r.views.size());
  // The corrected rays of stop 2 are the true rays.
  const Traverse truth = run(Pose::Identity());
  const RangedFeature& moved = m.corrected[6].features[10];
  const RangedFeature& real = truth.views[6].features[10];
  EXPECT_LT((moved.origin_world - real.origin_world).norm(), 0.02);
  EXPECT_LT((moved.direction_world - real.direction_world).norm(), 0.01);
  const RangedFeature& reported = r.views[6].features[10];
  EXPECT_LT((moved.origin_world - real.origin_world).norm(),
            0.5 * (reported.origin_world - real.origin_world).norm());
}

// The same traverse registered on the stereo hits: the hits of any view scatter about the
// surface, so the profile bias of the evidence maps is gone and every stop ends nearer.
TEST(RegisteredMap, OnTheStereoHitsTheStopsEndNearerThanOnTheEvidence) {
  const Vec3 eye2(1.5, 1.6, 0.45);
  const Pose off = error_move(eye2, Vec3(0.03, -0.025, 0.01), Vec3(0.3, -0.2, 1.0), 3 * kDeg);
  const Traverse r = run(off);
  double worst[2][4] = {};
  for (int k = 0; k < 2; ++k) {
    RegisterParams params;  // each with its residual as `evgrid map --register` has it
    params.residual = k == 0 ? Residual::kMatchPartial : Residual::kOneMinusWorking;
    const RegisteredMap m = build_registered_map(
        room_grid(), make_equilateral_rig({}), r.views, r.stops, SensorModel(), MapOptions(),
        params, {}, {}, k == 0 ? SamplesFrom::kEvidence : SamplesFrom::kHits);
    for (int s = 1; s < 4; ++s)
      worst[k][s] = worst_within(m.stops[std::size_t(s)].correction,
                                 s == 2 ? off : Pose::Identity(), r.eyes[s], 1.0);
  }
  // Measured: evidence 11.1, 13.7, 14.6 mm; hits 5.6, 7.3, 3.2 mm (worst case within 1 m). The
  // hits are not exact either: each lies within half a hypothesis step of its surface.
  for (int s = 1; s < 4; ++s) {
    EXPECT_LT(worst[1][s], 0.7 * worst[0][s]) << "stop " << s << ", evidence " << worst[0][s];
    EXPECT_LT(worst[1][s], 0.010) << "stop " << s;
  }
}

// Every stop reported exactly, but stop 2 given a wrong correction (as a registration against
// too little of the map might leave it): one sweep registers it against the other three stops'
// hits, not its own, and brings it back; the stops that were right stay near.
TEST(RegisteredMap, ASweepBringsBackAStopLeftOffByItsFirstRegistration) {
  const Traverse r = run(Pose::Identity());
  const Vec3 eye2 = r.eyes[2];
  const Pose wrong = error_move(eye2, Vec3(0.03, -0.025, 0.01), Vec3(0.3, -0.2, 1.0), 2 * kDeg);
  OdometryPrior odometry;
  odometry.sigma << 0.02, 0.02, 1e-3, 1e-3, 1e-3, 1 * kDeg;
  for (std::size_t v = 0; v < r.views.size(); ++v)
    odometry.rig_position.push_back(r.eyes[std::size_t(r.stops[v])]);
  const double before = worst_within(wrong, Pose::Identity(), eye2, 1.0);
  EXPECT_GT(before, 0.05);
  for (int k = 0; k < 2; ++k) {
    std::vector<StopRegistration> stops(4);
    stops[2].correction = wrong;
    RegisterParams params;
    params.residual = Residual::kPointToPlane;
    refine_stops(room_grid(), r.views, r.stops, SensorModel(), params, k == 0 ? 2 : 6, stops, {},
                 k == 0 ? OdometryPrior{} : odometry);
    EXPECT_TRUE(stops[0].correction.isApprox(Pose::Identity())) << "stop 0 fixes the frame";
    EXPECT_TRUE(stops[2].registered);
    const double after = worst_within(stops[2].correction, Pose::Identity(), eye2, 1.0);
    // Measured: 8.7 mm alone (2 sweeps), 8.6 mm with the prior (6 sweeps: through the prior,
    // stop 2's error reaches its neighbours first and leaves them over the later sweeps), from
    // 87 mm; worst case within 1 m. The hits' own floor here is about 5-10 mm.
    EXPECT_LT(after, 0.012) << (k ? "with" : "without") << " the prior";
    for (int s : {1, 3})
      EXPECT_LT(worst_within(stops[std::size_t(s)].correction, Pose::Identity(),
                             r.eyes[std::size_t(s)], 1.0),
                0.012)
          << s;
  }
}

// With nothing in the samples to move it the other way, a swept stop lands where its two
// neighbours' corrections put it: their mean, each carried to its rig (same_error_at).
TEST(RegisteredMap, ASweptStopIsPulledToItsNeighboursMean) {
  const Traverse r = run(Pose::Identity());
  OdometryPrior odometry;
  odometry.sigma << 0.002, 0.002, 1e-4, 1e-4, 1e-4, 0.05 * kDeg;  // far tighter than the hits
  for (std::size_t v = 0; v < r.views.size(); ++v)
    odometry.rig_position.push_back(r.eyes[std::size_t(r.stops[v])]);
  std::vector<StopRegistration> stops(4);
  // Stops 1 and 3 both shifted 4 cm along x: stop 2's neighbours agree it is shifted so too.
  const Pose shift(Eigen::Translation3d(0.04, 0, 0));
  stops[1].correction = shift;
  stops[3].correction = shift;
  RegisterParams params;
  params.residual = Residual::kPointToPlane;
  params.registration_sigma_m = 0.05;  // the samples trusted little
  refine_stops(room_grid(), r.views, r.stops, SensorModel(), params, 1, stops, {}, odometry);
  // Swept forward: stop 1, between stop 0 and stop 2 (neither shifted), moves back (measured
  // 0.0 mm); stop 2 then lands between stop 1 and stop 3 (measured 20.0 mm).
  const double x1 = stops[1].correction.translation().x();
  const double x2 = stops[2].correction.translation().x();
  EXPECT_NEAR(x1, 0.0, 0.01);
  EXPECT_NEAR(x2, 0.5 * (x1 + 0.04), 0.004);
}

TEST(RegisteredMap, SweepsOnTheEvidenceOrOutOfRangeAreRefused) {
  const Traverse r = run(Pose::Identity());
  std::vector<StopRegistration> three(3);
  EXPECT_THROW(refine_stops(room_grid(), r.views, r.stops, SensorModel(), {}, 1, three),
               InputError);
  for (const auto& [from, sweeps] :
       {std::pair{SamplesFrom::kEvidence, 1}, std::pair{SamplesFrom::kHits, -1},
        std::pair{SamplesFrom::kHits, 101}})
    EXPECT_THROW((void)build_registered_map(room_grid(), make_equilateral_rig({}), r.views, r.stops,
                                            SensorModel(), MapOptions(), {}, {}, {}, from, sweeps),
                 InputError)
        << sweeps;
}

TEST(RegisteredMap, RelativeStopSigmaFollowsTheStatedModel) {
  io::PoseNoise n;
  n.drift_m_per_stop = 0.02;
  n.drift_rad_per_stop = 1 * kDeg;
  const Vec6 drift = relative_stop_sigma(n, 3);
  EXPECT_DOUBLE_EQ(drift[0], 0.02);
  EXPECT_DOUBLE_EQ(drift[1], 0.02);
  EXPECT_DOUBLE_EQ(drift[2], 1e-3);  // drift is planar: z, roll and pitch at the floor
  EXPECT_DOUBLE_EQ(drift[3], 1e-3);
  EXPECT_DOUBLE_EQ(drift[5], 1 * kDeg);
  n = {};
  n.stop_m = 0.01;
  n.jitter_rad = 0.003;
  const Vec6 stop = relative_stop_sigma(n, 2);  // the stop's error twice, the jitter averaged
  EXPECT_NEAR(stop[2], 0.01 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(stop[4], 0.003, 1e-12);
}

TEST(RegisteredMap, ThePreviousStopsErrorIsCarriedToTheNextRig) {
  // A stop whose rig at `from` was reported 3 cm off and turned 2 degrees about itself: the
  // next stop, a metre on, gets the same shift and the same turn about its own rig.
  const Vec3 from(1, 2, 0.5), to(2, 2.3, 0.5);
  const Pose C = error_move(from, Vec3(0.03, -0.01, 0), Vec3(0, 0, 1), 2 * kDeg);
  const Pose next = same_error_at(C, from, to);
  EXPECT_TRUE(next.linear().isApprox(C.linear()));
  EXPECT_LT(((next * to - to) - (C * from - from)).norm(), 1e-12);
  // The correction itself would have swung the next rig sideways by about 2 degrees x 1 m.
  EXPECT_GT(((C * to - to) - (C * from - from)).norm(), 0.03);
}

TEST(RegisteredMap, AnOdometryPriorHoldsStopsTheReportedMotionGotRight) {
  // Every stop reported exactly: registration alone still moves them by the profile bias; the
  // odometry's stated 2 cm and 1 degree a stop (and its flat floor) holds them nearer.
  const Traverse r = run(Pose::Identity());
  OdometryPrior odometry;
  odometry.sigma << 0.02, 0.02, 1e-3, 1e-3, 1e-3, 1 * kDeg;
  for (std::size_t v = 0; v < r.views.size(); ++v)
    odometry.rig_position.push_back(r.eyes[std::size_t(r.stops[v])]);
  const RegisteredMap alone = build_registered_map(room_grid(), make_equilateral_rig({}), r.views,
                                                   r.stops, SensorModel(), MapOptions(), {});
  RegisterParams params;
  params.registration_sigma_m = 0.015;  // the evidence trusted to 15 mm, the odometry to 20
  const RegisteredMap held =
      build_registered_map(room_grid(), make_equilateral_rig({}), r.views, r.stops, SensorModel(),
                           MapOptions(), params, {}, odometry);
  double worst_alone = 0, worst_held = 0;
  for (int s = 1; s < 4; ++s) {
    const std::size_t k = std::size_t(s);
    worst_alone = std::max(
        worst_alone, worst_within(alone.stops[k].correction, Pose::Identity(), r.eyes[k], 1.0));
    worst_held = std::max(worst_held,
                          worst_within(held.stops[k].correction, Pose::Identity(), r.eyes[k], 1.0));
  }
  EXPECT_LT(worst_held, 0.7 * worst_alone) << "alone " << worst_alone << ", held " << worst_held;
  EXPECT_LT(worst_held, 0.012);
}

TEST(RegisteredMap, AnOdometryPriorOfTheWrongLengthIsRefused) {
  const Traverse r = run(Pose::Identity());
  OdometryPrior odometry;
  odometry.sigma << 0.02, 0.02, 1e-3, 1e-3, 1e-3, 1 * kDeg;
  odometry.rig_position.assign(r.views.size() - 1, Vec3::Zero());
  EXPECT_THROW((void)build_registered_map(room_grid(), make_equilateral_rig({}), r.views, r.stops,
                                          SensorModel(), MapOptions(), {}, {}, odometry),
               InputError);
}

TEST(RegisteredMap, PointToPlaneOnTheEvidenceIsRefused) {
  const Traverse r = run(Pose::Identity());
  RegisterParams params;
  params.residual = Residual::kPointToPlane;
  EXPECT_THROW((void)build_registered_map(room_grid(), make_equilateral_rig({}), r.views, r.stops,
                                          SensorModel(), MapOptions(), params, {}, {},
                                          SamplesFrom::kEvidence),
               InputError);
}

TEST(RegisteredMap, MismatchedStopNumbersAreRefused) {
  const Traverse r = run(Pose::Identity());
  std::vector<int> stops = r.stops;
  stops.pop_back();
  EXPECT_THROW((void)build_registered_map(room_grid(), make_equilateral_rig({}), r.views, stops,
                                          SensorModel(), MapOptions(), {}),
               InputError);
}

}  // namespace
}  // namespace evg::mapper
