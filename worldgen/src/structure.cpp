#include "structure.hpp"

#include <algorithm>
#include <cmath>

namespace evg::worldgen::detail {
namespace {

constexpr double kDoorWidth = 0.9, kPosterWidth = 0.6;

/// Zone of the open cells along one face of a wall piece over lattice span [s0, s1), or -1
/// unless every one is open, in one zone, and not a doorway.
int face_zone(const Layout& layout, const Raster& raster, const Rect& r, bool horizontal,
              bool positive, int s0, int s1) {
  int zone = -2;
  for (int s = s0; s < s1; ++s) {
    const int x = horizontal ? s : (positive ? r.x1 : r.x0 - 1);
    const int y = horizontal ? (positive ? r.y1 : r.y0 - 1) : s;
    const int z = raster.zone_at(x, y);
    if (z < 0 || layout.zones[std::size_t(z)].kind == ZoneKind::kDoorway) return -1;
    if (zone != -2 && z != zone) return -1;
    zone = z;
  }
  return zone < 0 ? -1 : zone;
}

WallPiece wall_piece(const Layout& layout, const Raster& raster, const Rect& r, Rng& rng) {
  WallPiece w;
  const bool horizontal = r.x1 - r.x0 >= r.y1 - r.y0;
  if (horizontal) {
    const double yc = metres(r.y0 + r.y1) / 2;
    w.a = Vec2(metres(r.x0), yc);
    w.b = Vec2(metres(r.x1), yc);
    w.thickness_m = metres(r.y1 - r.y0);
  } else {
    const double xc = metres(r.x0 + r.x1) / 2;
    w.a = Vec2(xc, metres(r.y0));
    w.b = Vec2(xc, metres(r.y1));
    w.thickness_m = metres(r.x1 - r.x0);
  }
  const int s0 = horizontal ? r.x0 : r.y0, s1 = horizontal ? r.x1 : r.y1;
  // The finish of the zone it faces, on whichever side is open.
  for (const bool positive : {true, false}) {
    const int mid = (s0 + s1) / 2;
    const int x = horizontal ? mid : (positive ? r.x1 : r.x0 - 1);
    const int y = horizontal ? (positive ? r.y1 : r.y0 - 1) : mid;
    if (raster.zone_at(x, y) >= 0) {
      w.finish = layout.zones[std::size_t(raster.zone_at(x, y))].wall_material;
      break;
    }
  }
  // A feature needs a plain wall (one lattice thickness) long enough to hold it with margin.
  const double length = (w.b - w.a).norm();
  if (r.x1 - r.x0 != kWallUnits && r.y1 - r.y0 != kWallUnits) return w;
  const double roll = rng.uniform();
  const WallFeature::Kind kind = roll < 0.3    ? WallFeature::Kind::kDoor
                                 : roll < 0.45 ? WallFeature::Kind::kPoster
                                               : WallFeature::Kind::kNone;
  const double width = kind == WallFeature::Kind::kDoor ? kDoorWidth : kPosterWidth;
  if (kind == WallFeature::Kind::kNone || length < width + 0.6) return w;
  const double at = std::round(rng.uniform(width / 2 + 0.3, length - width / 2 - 0.3) / kUnit) * kUnit;
  const int span0 = s0 + int(std::floor((at - width / 2) / kUnit)) - 1;
  const int span1 = s0 + int(std::ceil((at + width / 2) / kUnit)) + 1;
  const bool positive = rng.chance(0.5);
  for (const bool side : {positive, !positive}) {
    if (face_zone(layout, raster, r, horizontal, side, span0, span1) < 0) continue;
    w.feature.kind = kind;
    w.feature.at_m = at;
    // a -> b runs along +x or +y; its left is +y or -x.
    w.feature.left = horizontal ? side : !side;
    const Vec2 along = (w.b - w.a).normalized();
    const Vec2 normal = horizontal ? Vec2(0, side ? 1 : -1) : Vec2(side ? 1 : -1, 0);
    // The poster's image faces its -y: turn that onto the face's outward normal.
    w.feature.position = w.a + along * at + normal * (w.thickness_m / 2 + 0.01);
    w.feature.yaw_deg = std::atan2(normal.x(), -normal.y()) * 180.0 / M_PI;
    w.feature.base_m = std::round(rng.uniform(0.8, 1.3) / 0.01) * 0.01;
    break;
  }
  return w;
}

}  // namespace

double distance_to_path(const std::vector<Vec2>& path, const Vec2& p) {
  double best = path.empty() ? 1e9 : (p - path.front()).norm();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec2 d = path[i + 1] - path[i];
    const double t = std::clamp((p - path[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (path[i] + t * d)).norm());
  }
  return best;
}

Structure make_structure(const Layout& layout, const Raster& raster, Rng& rng,
                         double clearance_m) {
  Structure s;
  const Eigen::Vector2i o = raster.offset();
  s.lo = Vec2(metres(o.x()), metres(o.y()));
  s.hi = Vec2(metres(o.x() + raster.width()), metres(o.y() + raster.height()));
  for (const Zone& z : layout.zones) s.max_ceiling_m = std::max(s.max_ceiling_m, z.ceiling_m);
  s.top_m = s.max_ceiling_m + 0.05;

  Rng features = rng.fork(1);
  const auto walls = raster.cover([&](int x, int y) { return raster.wall(x, y); },
                                  [](int, int) { return 0; });
  for (const auto& [r, label] : walls) s.walls.push_back(wall_piece(layout, raster, r, features));

  // Ceiling pieces: open cells of one height each.
  const auto ceilings = raster.cover(
      [&](int x, int y) { return raster.open(x, y); },
      [&](int x, int y) {
        return int(std::lround(layout.zones[std::size_t(raster.zone_at(x, y))].ceiling_m * 100));
      });
  for (const auto& [r, cm] : ceilings)
    s.ceilings.push_back({Vec2(metres(r.x0), metres(r.y0)), Vec2(metres(r.x1), metres(r.y1)),
                          cm / 100.0});

  // Lights: one per 4 m of each corridor or branch, one per room, just under its ceiling
  // (every light costs a shadow ray per rendered sample: simulation time grows with them).
  for (const Zone& z : layout.zones) {
    if (z.kind == ZoneKind::kDoorway) continue;
    const double w = metres(z.rect.x1 - z.rect.x0), h = metres(z.rect.y1 - z.rect.y0);
    const int nx = z.kind == ZoneKind::kRoom ? 1 : std::max(1, int(std::round(w / 4.0)));
    const int ny = z.kind == ZoneKind::kRoom ? 1 : std::max(1, int(std::round(h / 4.0)));
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        s.lights.emplace_back(metres(z.rect.x0) + w * (i + 0.5) / nx,
                              metres(z.rect.y0) + h * (j + 0.5) / ny, z.ceiling_m - 0.05);
  }

  // Pillars in rooms and wide corridors, clear of the path.
  Rng pillars = rng.fork(2);
  for (int tries = 0, wanted = pillars.integer(0, 2); tries < 20 && int(s.pillars.size()) < wanted;
       ++tries) {
    const Zone& z = layout.zones[std::size_t(pillars.integer(0, int(layout.zones.size()) - 1))];
    if (z.kind == ZoneKind::kDoorway || z.kind == ZoneKind::kBranch) continue;
    Pillar p;
    p.sides = pillars.chance(0.5) ? 8 : 4;
    p.radius_m = std::round(pillars.uniform(0.14, 0.22) / 0.01) * 0.01;
    const double margin = p.radius_m + 0.4;
    const Vec2 lo(metres(z.rect.x0) + margin, metres(z.rect.y0) + margin);
    const Vec2 hi(metres(z.rect.x1) - margin, metres(z.rect.y1) - margin);
    if (!(lo.array() < hi.array()).all()) continue;
    p.position = Vec2(std::round(pillars.uniform(lo.x(), hi.x()) / kUnit) * kUnit,
                      std::round(pillars.uniform(lo.y(), hi.y()) / kUnit) * kUnit);
    if (distance_to_path(layout.path, p.position) < clearance_m + p.radius_m + 0.2) continue;
    bool apart = true;
    for (const Pillar& q : s.pillars) apart = apart && (q.position - p.position).norm() > 1.0;
    if (!apart) continue;
    // Up to the ceiling over its own cell (zones that overlap may differ in height).
    const int cell = raster.zone_at(int(std::floor(p.position.x() / kUnit)),
                                    int(std::floor(p.position.y() / kUnit)));
    if (cell < 0) continue;
    p.height_m = layout.zones[std::size_t(cell)].ceiling_m;
    s.pillars.push_back(p);
  }
  return s;
}

}  // namespace evg::worldgen::detail
