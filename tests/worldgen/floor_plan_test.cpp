// The floor plan under a generated world: zones rasterised, walls a wall's thickness around the
// open floor and nowhere else, covers that tile exactly, and every style's path on open floor.
#include <gtest/gtest.h>

#include <set>

#include "layout.hpp"
#include "raster.hpp"
#include "structure.hpp"

namespace evg::worldgen::detail {
namespace {

Layout l_shape() {
  Layout l;
  l.zones.push_back({Rect{0, 0, 40, 10}, ZoneKind::kCorridor, 2.5, 0});
  l.zones.push_back({Rect{30, 0, 40, 30}, ZoneKind::kCorridor, 2.8, 1});
  l.path = {Vec2(0.25, 0.25), Vec2(1.75, 0.25), Vec2(1.75, 1.25)};
  return l;
}

TEST(FloorPlan, AnLShapeRasterisesWithTheEarlierZoneOwningTheCorner) {
  const Raster r(l_shape());
  EXPECT_EQ(r.zone_at(35, 5), 0);  // in both: the first listed
  EXPECT_EQ(r.zone_at(35, 20), 1);
  EXPECT_EQ(r.zone_at(10, 20), -1);
  EXPECT_TRUE(r.open(0, 0));
  EXPECT_FALSE(r.open(-1, 0));
  // Walls: closed cells within two cells (Chebyshev) of open floor, and only those.
  EXPECT_TRUE(r.wall(-1, 5));
  EXPECT_TRUE(r.wall(-2, -2));
  EXPECT_FALSE(r.wall(-3, 5));
  EXPECT_TRUE(r.wall(29, 11));   // the inner corner
  EXPECT_FALSE(r.wall(27, 13));  // three cells from both arms
  EXPECT_FALSE(r.wall(5, 5));    // open floor is not wall
}

TEST(FloorPlan, CoversTileTheirCellsExactlyOnceAndKeepLabelsApart) {
  const Layout l = l_shape();
  const Raster r(l);
  const auto pieces = r.cover([&](int x, int y) { return r.open(x, y); },
                              [&](int x, int y) { return r.zone_at(x, y); });
  std::set<std::pair<int, int>> seen;
  for (const auto& [rect, label] : pieces)
    for (int y = rect.y0; y < rect.y1; ++y)
      for (int x = rect.x0; x < rect.x1; ++x) {
        EXPECT_TRUE(seen.insert({x, y}).second) << "covered twice: " << x << ", " << y;
        EXPECT_EQ(r.zone_at(x, y), label);
      }
  EXPECT_EQ(seen.size(), std::size_t(40 * 10 + 10 * 20));
  EXPECT_EQ(pieces.size(), 2u);  // one per zone, greedy rows first
}

TEST(FloorPlan, WallPiecesCoverEveryWallCellAndNoOpenOne) {
  const Layout l = l_shape();
  const Raster r(l);
  Rng rng(3);
  const Structure s = make_structure(l, r, rng, 0.25);
  // Every wall cell lies in one piece, no open cell in any.
  std::set<std::pair<int, int>> covered;
  for (const WallPiece& w : s.walls) {
    const bool horizontal = w.a.y() == w.b.y();
    const double half = w.thickness_m / 2;
    const int x0 = int(std::lround((std::min(w.a.x(), w.b.x()) - (horizontal ? 0 : half)) / kUnit));
    const int x1 = int(std::lround((std::max(w.a.x(), w.b.x()) + (horizontal ? 0 : half)) / kUnit));
    const int y0 = int(std::lround((std::min(w.a.y(), w.b.y()) - (horizontal ? half : 0)) / kUnit));
    const int y1 = int(std::lround((std::max(w.a.y(), w.b.y()) + (horizontal ? half : 0)) / kUnit));
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        EXPECT_FALSE(r.open(x, y)) << x << ", " << y;
        EXPECT_TRUE(covered.insert({x, y}).second) << x << ", " << y;
      }
  }
  for (int y = r.offset().y(); y < r.offset().y() + r.height(); ++y)
    for (int x = r.offset().x(); x < r.offset().x() + r.width(); ++x)
      EXPECT_EQ(r.wall(x, y), covered.count({x, y}) == 1) << x << ", " << y;
  // Ceilings: one piece per height here, reaching the top; lights under them.
  ASSERT_EQ(s.ceilings.size(), 2u);
  EXPECT_DOUBLE_EQ(s.max_ceiling_m, 2.8);
  EXPECT_NEAR(s.top_m, 2.85, 1e-12);
  for (const Vec3& light : s.lights) EXPECT_LT(light.z(), 2.8);
}

TEST(FloorPlan, DistanceToThePathIsToTheNearestSegment) {
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(2, 0), Vec2(2, 2)};
  EXPECT_NEAR(distance_to_path(path, Vec2(1, 0.5)), 0.5, 1e-12);
  EXPECT_NEAR(distance_to_path(path, Vec2(3, 1)), 1.0, 1e-12);
  EXPECT_NEAR(distance_to_path(path, Vec2(-1, 0)), 1.0, 1e-12);
}

/// Every point of every path segment lies on open floor at least `clearance` from a closed cell.
void expect_path_on_open_floor(const Layout& l, const Raster& r, double clearance) {
  for (std::size_t i = 0; i + 1 < l.path.size(); ++i)
    for (double t = 0; t <= 1.0; t += 0.01) {
      const Vec2 p = l.path[i] + t * (l.path[i + 1] - l.path[i]);
      for (double dx = -clearance; dx <= clearance + 1e-9; dx += clearance / 2)
        for (double dy = -clearance; dy <= clearance + 1e-9; dy += clearance / 2) {
          if (dx * dx + dy * dy > clearance * clearance + 1e-9) continue;
          EXPECT_TRUE(r.open(int(std::floor((p.x() + dx) / kUnit)),
                             int(std::floor((p.y() + dy) / kUnit))))
              << "segment " << i << " at t " << t;
        }
    }
}

TEST(FloorPlan, EveryStylesPathRunsOnOpenFloorClearOfTheWalls) {
  for (const Style style : {Style::kCorridor, Style::kOffice, Style::kLoop})
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      Rng rng(seed);
      const Layout l = make_layout(style, rng);
      if (l.zones.empty()) continue;  // the generator draws again
      SCOPED_TRACE(std::string(style_name(style)) + " seed " + std::to_string(seed));
      ASSERT_GE(l.path.size(), 2u);
      // Doorways are 0.9 m at least: the robot's 0.25 m radius passes with 0.2 m spare.
      expect_path_on_open_floor(l, Raster(l), 0.25);
    }
}

TEST(FloorPlan, ALoopClosesAndAnOfficeVisitsARoom) {
  Rng a(5);
  const Layout loop = make_layout(Style::kLoop, a);
  ASSERT_FALSE(loop.zones.empty());
  EXPECT_EQ(loop.path.front(), loop.path.back());
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng b(seed);
    const Layout office = make_layout(Style::kOffice, b);
    if (office.zones.empty()) continue;
    EXPECT_GE(office.rooms, 1);
    // The path enters a room: some waypoint lies in a room zone.
    const Raster r(office);
    bool in_room = false;
    for (const Vec2& p : office.path) {
      const int z = r.zone_at(int(std::floor(p.x() / kUnit)), int(std::floor(p.y() / kUnit)));
      in_room = in_room || (z >= 0 && office.zones[std::size_t(z)].kind == ZoneKind::kRoom);
    }
    EXPECT_TRUE(in_room) << "seed " << seed;
  }
}

}  // namespace
}  // namespace evg::worldgen::detail
