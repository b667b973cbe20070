#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <random>

#include "evg/core/error.hpp"
#include "evg/map/map_builder.hpp"

namespace evg::mapper {
namespace {

constexpr double kWallX = 2.0;  // a wall filling x in [2.00, 2.02)

GridSpec wall_grid() {
  GridSpec s;
  s.dims = CellIndex(128, 64, 48);
  s.cell_size = 0.02;
  s.origin = Vec3(0, -0.64, 0.0);
  return s;
}

// Hypotheses one pixel of disparity apart (f 554 px, b 0.12 m), at least 2 cm.
std::vector<float> hypotheses() {
  std::vector<float> r{0.3f};
  while (r.back() < 4.0f) r.push_back(r.back() + std::max(0.02f, r.back() * r.back() / 66.5f));
  return r;
}

// One view of rays at the wall from `origin`; a fraction `wrong` of them also dip, a little
// deeper, at a random range in front of the wall (the occlusion case's compromise ranges).
ViewRanges wall_view(const Vec3& origin, unsigned seed, double wrong) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0), chance(100.0, 400.0);
  ViewRanges v;
  v.view_id = "v" + std::to_string(seed);
  const std::vector<float> r = hypotheses();
  for (int n = 0; n < 800; ++n) {
    RangedFeature f;
    f.camera = n % 3;
    f.origin_world = origin;
    f.direction_world = Vec3(1.0, 0.3 * u(rng), 0.3 * u(rng)).normalized();
    const double range = (kWallX - origin.x()) / f.direction_world.x();
    f.ranges = r;
    for (std::size_t k = 0; k < r.size(); ++k) f.costs.push_back(float(chance(rng)));
    std::size_t k = std::min_element(r.begin(), r.end(),
                                     [&](float a, float b) {
                                       return std::abs(a - range) < std::abs(b - range);
                                     }) -
                    r.begin();
    f.costs[k] = 3.0f;
    f.best = int(k);
    if (u01(rng) < wrong) {
      f.best = int(u01(rng) * (k - 1));
      f.costs[k] = 3.6f;
      f.costs[f.best] = 3.0f;
    }
    v.features.push_back(f);
  }
  return v;
}

Rig test_rig() { return make_equilateral_rig(EquilateralRigParams()); }

std::vector<ViewRanges> wall_views(int count = 4) {
  std::vector<ViewRanges> views;
  for (int i = 0; i < count; ++i)
    views.push_back(
        wall_view(Vec3(0.3, -0.3 + 0.6 * i / std::max(1, count - 1), 0.45), 10 + i, 0.1));
  return views;
}

TEST(MapBuilderViews, WallIsOccupiedAndTheSpaceInFrontEmpty) {
  const SensorModel m;
  MapStats stats;
  // Sixteen views: empty evidence is weak per ray and carves only the cells its axis passes
  // near (a wrong far range must not carve a surface in one glance), so free space needs
  // many rays to become empty.
  const auto g =
      build_map_from_ranges(wall_grid(), test_rig(), wall_views(16), m, MapOptions(), {}, &stats);
  EXPECT_EQ(stats.views, 16u);
  EXPECT_GT(stats.rays_added, 12000u);
  const Thresholds th;
  std::size_t wall_occ = 0, wall_seen = 0, front_empty = 0, front_seen = 0, front_occ = 0;
  for (int k = 0; k < 48; ++k)
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 128; ++i) {
        const float v = g.at(CellIndex(i, j, k));
        if (v == 0.0f) continue;
        const double x = (i + 0.5) * 0.02;
        if (i == 100) ++wall_seen, wall_occ += th.classify(v) == CellClass::kOccupied;
        if (x > 0.6 && x < 1.8) {
          ++front_seen;
          front_empty += th.classify(v) == CellClass::kEmpty;
          front_occ += th.classify(v) == CellClass::kOccupied;
        }
      }
  EXPECT_GT(wall_seen, 500u);
  EXPECT_GT(double(wall_occ) / wall_seen, 0.6);
  EXPECT_GT(double(front_empty) / front_seen, 0.8);
  EXPECT_LT(double(front_occ) / front_seen, 0.01);
  for (float v : g.values()) EXPECT_LE(std::abs(v), float(m.cell_clamp));
}

TEST(MapBuilderViews, ResultDoesNotDependOnThreadCount) {
  const auto views = wall_views();
  for (bool probe : {false, true}) {
    MapOptions o;
    o.prior_probe = probe;
    o.batch_rays = 700;
    const auto a = build_map_from_ranges(wall_grid(), test_rig(), views, SensorModel(), o);
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    o.batch_rays = 4096;
    const auto b = build_map_from_ranges(wall_grid(), test_rig(), views, SensorModel(), o);
    EXPECT_TRUE(a.values() == b.values()) << "prior probe " << probe;
  }
}

TEST(MapBuilderViews, PriorProbeReducesFalseOccupiedInFrontOfTheWall) {
  // Many wrong ranges: Prior Probe pulls later views' ranges to the accumulated wall.
  std::vector<ViewRanges> views;
  for (int i = 0; i < 8; ++i)
    views.push_back(wall_view(Vec3(0.3, -0.35 + 0.1 * i, 0.45), 40 + i, 0.3));
  auto false_occupied = [&](bool probe) {
    MapOptions o;
    o.prior_probe = probe;
    SensorModel m;
    m.prior_probe_scale = 1.0;
    const auto g = build_map_from_ranges(wall_grid(), test_rig(), views, m, o);
    std::size_t n = 0;
    for (std::size_t c = 0; c < g.size(); ++c) {
      const int i = int(c % 128);
      n += (i > 30 && i < 95 && g[c] > 0.5f);
    }
    return n;
  };
  EXPECT_LT(false_occupied(true), false_occupied(false));
}

TEST(MapBuilderViews, ConsistencyPassKeepsWrongFarRangesFromCarvingTheWall) {
  // The upper part of the wall (rays rising more than 0.1) is matched mostly wrongly, as a
  // bare wall seen from afar can be: nine rays in ten match better somewhere 0.2-2.3 m behind
  // it (scattered: no two agree) than on it.
  std::vector<ViewRanges> views = wall_views(16);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (ViewRanges& v : views)
    for (RangedFeature& f : v.features) {
      if (f.direction_world.z() < 0.1 || u01(rng) > 0.9) continue;
      const double r = f.ranges[f.best] + 0.2 + u01(rng) * 2.1;
      const int far =
          int(std::lower_bound(f.ranges.begin(), f.ranges.end(), float(r)) - f.ranges.begin());
      f.costs[f.best] = 6.0f;  // clearly worse: the posterior is all at the wrong range
      f.best = std::min(far, int(f.ranges.size()) - 1);
      f.costs[f.best] = 3.0f;
    }
  GridSpec deep = wall_grid();
  deep.dims.x() = 256;  // 5.12 m: the wrong ranges lie inside the grid
  auto wall_empty = [&](bool consistency, MapStats* stats) {
    MapOptions o;
    o.consistency_pass = consistency;
    SensorModel m;
    m.contested_support_log_odds = 0;  // the pass alone
    const auto g = build_map_from_ranges(deep, test_rig(), views, m, o, {}, stats);
    std::size_t n = 0;
    for (std::size_t c = 0; c < g.size(); ++c) n += (c % 256 == 100 && g[c] < -0.5f);
    return n;
  };
  MapStats one, two;
  const std::size_t carved_one_pass = wall_empty(false, &one);
  const std::size_t carved_two_passes = wall_empty(true, &two);
  EXPECT_GT(carved_one_pass, 50u);
  // About 40% fewer here, where the wrong rays outnumber the right ones nine to one.
  EXPECT_LT(carved_two_passes, carved_one_pass * 3 / 4);
  EXPECT_EQ(one.rays_dropped + one.rays_unconfirmed + one.rays_truncated, 0u);
  EXPECT_GT(two.rays_dropped + two.rays_unconfirmed, 1000u);
}

TEST(MapBuilderViews, ViewListsParseIndicesRangesAndIds) {
  io::Dataset d;
  for (int i = 0; i < 6; ++i) {
    io::ViewRecord v;
    v.id = "v00" + std::to_string(i);
    v.kind = i == 5 ? io::ViewKind::kOverhead : io::ViewKind::kGround;
    d.views.push_back(v);
  }
  EXPECT_EQ(parse_view_list(d, "0,2-4,v005"), (std::vector<std::size_t>{0, 2, 3, 4, 5}));
  EXPECT_EQ(ground_views(d), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_THROW((void)parse_view_list(d, "7"), InputError);
  EXPECT_THROW((void)parse_view_list(d, "4-2"), InputError);
  EXPECT_THROW((void)parse_view_list(d, "x"), InputError);
  EXPECT_THROW((void)parse_view_list(d, ""), InputError);
}

// Stereo, map and learn range only ground views: a training or overhead view is named.
TEST(MapBuilderViews, AGroundViewListRefusesTrainingAndOverheadViewsNamingThem) {
  io::Dataset d;
  const io::ViewKind kinds[] = {io::ViewKind::kGround, io::ViewKind::kGround,
                                io::ViewKind::kOverhead, io::ViewKind::kTraining};
  for (int i = 0; i < 4; ++i) {
    io::ViewRecord v;
    v.id = "v00" + std::to_string(i);
    v.kind = kinds[i];
    d.views.push_back(v);
  }
  EXPECT_EQ(parse_ground_view_list(d, "0-1"), (std::vector<std::size_t>{0, 1}));
  for (const char* list : {"0,v002", "v003", "1-3"}) {
    try {
      (void)parse_ground_view_list(d, list);
      FAIL() << list << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "--views");
      const std::string what = e.what();
      EXPECT_TRUE(what.find("v002 is an overhead view") != std::string::npos ||
                  what.find("v003 is a training view") != std::string::npos)
          << what;
    }
  }
}

TEST(MapBuilderViews, BuildMapRejectsMissingViews) {
  io::Dataset d;
  d.grid = wall_grid();
  d.rig = test_rig();
  const ViewRanger ranger = [](const io::Dataset&, std::size_t) { return ViewRanges(); };
  EXPECT_THROW((void)build_map(d, {3}, ranger, SensorModel(), MapOptions()), InputError);
}

}  // namespace
}  // namespace evg::mapper
