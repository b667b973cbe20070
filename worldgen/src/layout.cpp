#include "layout.hpp"

#include <algorithm>
#include <cstdlib>

namespace evg::worldgen::detail {
namespace {

using V2i = Eigen::Vector2i;

const V2i kDirections[4] = {V2i(1, 0), V2i(0, 1), V2i(-1, 0), V2i(0, -1)};
constexpr double kCeilings[] = {2.4, 2.5, 2.6, 2.8, 3.0};
constexpr int kWallFinishes = 4;  // scene_writer.cpp: paints and a wood panelling

double ceiling(Rng& rng) { return kCeilings[rng.integer(0, 4)]; }

Rect rect_of(const V2i& p, const V2i& q) {
  return {std::min(p.x(), q.x()), std::min(p.y(), q.y()), std::max(p.x(), q.x()),
          std::max(p.y(), q.y())};
}

Rect leg_rect(const Leg& leg) { return rect_of(leg.a, leg.b).grown(leg.half); }

Vec2 point(const V2i& p) { return Vec2(metres(p.x()), metres(p.y())); }

V2i unit(const V2i& d) { return V2i(d.x() > 0 ? 1 : d.x() < 0 ? -1 : 0, d.y() > 0 ? 1 : d.y() < 0 ? -1 : 0); }

int length(const Leg& leg) { return (leg.b - leg.a).cwiseAbs().sum(); }

/// True when `r` keeps a wall's width from every zone but those in `except`.
bool fits(const Layout& layout, const Rect& r, std::initializer_list<int> except) {
  for (int i = 0; i < int(layout.zones.size()); ++i) {
    if (std::find(except.begin(), except.end(), i) != except.end()) continue;
    if (layout.zones[std::size_t(i)].rect.grown(kWallUnits).overlaps(r)) return false;
  }
  return true;
}

int add_zone(Layout& layout, const Rect& r, ZoneKind kind, double ceiling_m, int finish) {
  layout.zones.push_back({r, kind, ceiling_m, finish});
  return int(layout.zones.size()) - 1;
}

/// A corridor chain of `legs` legs turning left or right at each corner; false if a leg
/// could not be placed clear of the earlier ones.
bool add_chain(Layout& layout, Rng& rng, int legs, int min_len, int max_len, int min_half,
               int max_half) {
  V2i pos(0, 0);
  int dir = 0;
  for (int i = 0; i < legs; ++i) {
    Leg leg;
    leg.a = pos;
    leg.half = rng.integer(min_half, max_half);
    const int len = rng.integer(min_len, max_len);
    bool placed = false;
    // Try the drawn turn, then the other one.
    const int turn = rng.chance(0.5) ? 1 : 3;
    for (int attempt = 0; attempt < 2 && !placed; ++attempt) {
      const int d = i == 0 ? 0 : (dir + (attempt == 0 ? turn : 4 - turn)) % 4;
      leg.b = pos + kDirections[d] * len;
      const int previous = layout.legs.empty() ? -1 : layout.legs.back().zone;
      if (!fits(layout, leg_rect(leg), {previous})) continue;
      leg.zone = add_zone(layout, leg_rect(leg), ZoneKind::kCorridor, ceiling(rng),
                          rng.integer(0, kWallFinishes - 1));
      dir = d;
      placed = true;
    }
    if (!placed) return false;
    layout.legs.push_back(leg);
    pos = leg.b;
  }
  return true;
}

/// Where a room opens off a leg: the corridor's centre-line point across from the doorway,
/// and the room's centre [lattice units].
struct RoomVisit {
  V2i door_on_path;
  V2i centre;
  int leg = 0;
  int along = 0;  ///< from the leg's start
};

/// A room beside leg `li` on side `side` (+1 left of travel, -1 right), behind a wall with a
/// doorway; false if it does not fit.
bool add_room(Layout& layout, Rng& rng, int li, int side, RoomVisit* visit) {
  const Leg& leg = layout.legs[std::size_t(li)];
  const V2i d = unit(leg.b - leg.a);
  const V2i n = side * V2i(-d.y(), d.x());
  const int width = rng.integer(50, 80), depth = rng.integer(50, 80);
  const int len = length(leg);
  if (len < width + 8) return false;
  const int along = rng.integer(width / 2 + 4, len - width / 2 - 4);
  const V2i mid = leg.a + d * along;
  const int near = leg.half + kWallUnits;
  const Rect room = rect_of(mid - d * (width / 2) + n * near, mid + d * (width - width / 2) + n * (near + depth));
  if (!fits(layout, room, {leg.zone})) return false;
  const int door_width = rng.integer(18, 22);
  const int door_at = rng.integer(-(width / 2 - door_width / 2 - 4), width / 2 - door_width / 2 - 4);
  const V2i door_mid = mid + d * door_at;
  const Rect doorway = rect_of(door_mid - d * (door_width / 2) + n * (leg.half - 1),
                               door_mid + d * (door_width - door_width / 2) + n * (near + 1));
  const double room_ceiling = ceiling(rng);
  add_zone(layout, room, ZoneKind::kRoom, room_ceiling, rng.integer(0, kWallFinishes - 1));
  add_zone(layout, doorway, ZoneKind::kDoorway,
           std::min(room_ceiling, layout.zones[std::size_t(leg.zone)].ceiling_m),
           layout.zones[std::size_t(leg.zone)].wall_material);
  ++layout.rooms;
  if (visit) {
    visit->door_on_path = door_mid;
    // Walk straight in through the doorway to the room's middle depth.
    visit->centre = door_mid + n * (near + depth / 2);
    visit->leg = li;
    visit->along = along + door_at;
  }
  return true;
}

/// A dead-end branch off leg `li`: a junction.
bool add_branch(Layout& layout, Rng& rng, int li) {
  const Leg& leg = layout.legs[std::size_t(li)];
  const V2i d = unit(leg.b - leg.a);
  const int side = rng.chance(0.5) ? 1 : -1;
  const V2i n = side * V2i(-d.y(), d.x());
  const int half = rng.integer(12, 18), reach = rng.integer(30, 60);
  const int len = length(leg);
  if (len < 2 * half + 2 * leg.half + 8) return false;
  const int along = rng.integer(half + leg.half + 4, len - half - leg.half - 4);
  const V2i mid = leg.a + d * along;
  const Rect branch = rect_of(mid - d * half, mid + d * half + n * (leg.half + reach));
  if (!fits(layout, branch, {leg.zone})) return false;
  add_zone(layout, branch, ZoneKind::kBranch, layout.zones[std::size_t(leg.zone)].ceiling_m,
           rng.integer(0, kWallFinishes - 1));
  return true;
}

void chain_path(Layout& layout) {
  layout.path.push_back(point(layout.legs.front().a));
  for (const Leg& leg : layout.legs) layout.path.push_back(point(leg.b));
}

Layout corridor(Rng& rng) {
  Layout layout;
  if (!add_chain(layout, rng, rng.integer(2, 3), 60, 110, 16, 24)) return {};
  for (int tries = 0, rooms = rng.integer(1, 2); tries < 8 && layout.rooms < rooms; ++tries)
    add_room(layout, rng, rng.integer(0, int(layout.legs.size()) - 1), rng.chance(0.5) ? 1 : -1,
             nullptr);
  for (int tries = 0, branches = rng.integer(1, 2), placed = 0; tries < 8 && placed < branches; ++tries)
    placed += add_branch(layout, rng, rng.integer(0, int(layout.legs.size()) - 1));
  chain_path(layout);
  return layout;
}

Layout office(Rng& rng) {
  Layout layout;
  if (!add_chain(layout, rng, rng.integer(1, 2), 90, 150, 14, 20)) return {};
  std::vector<RoomVisit> visits;
  for (int tries = 0, rooms = rng.integer(3, 6); tries < 16 && layout.rooms < rooms; ++tries) {
    RoomVisit v;
    if (add_room(layout, rng, rng.integer(0, int(layout.legs.size()) - 1),
                 rng.chance(0.5) ? 1 : -1, &v))
      visits.push_back(v);
  }
  if (visits.empty()) return {};
  // Visit one or two rooms, in path order: in through the doorway to the room's middle, back.
  visits.resize(std::min<std::size_t>(visits.size(), rng.integer(1, 2)));
  std::sort(visits.begin(), visits.end(), [](const RoomVisit& a, const RoomVisit& b) {
    return a.leg != b.leg ? a.leg < b.leg : a.along < b.along;
  });
  layout.path.push_back(point(layout.legs.front().a));
  std::size_t next = 0;
  for (int li = 0; li < int(layout.legs.size()); ++li) {
    for (; next < visits.size() && visits[next].leg == li; ++next) {
      layout.path.push_back(point(visits[next].door_on_path));
      layout.path.push_back(point(visits[next].centre));
      layout.path.push_back(point(visits[next].door_on_path));
    }
    layout.path.push_back(point(layout.legs[std::size_t(li)].b));
  }
  // A detour that starts on a corner would repeat a waypoint: drop repeats.
  layout.path.erase(std::unique(layout.path.begin(), layout.path.end()), layout.path.end());
  return layout;
}

Layout loop(Rng& rng) {
  Layout layout;
  const int k = rng.integer(13, 16);
  const int w = rng.integer(100, 140);
  const int h = rng.integer(std::max(70, 4 * k + 16), 100);
  const V2i corners[4] = {V2i(k, k), V2i(w - k, k), V2i(w - k, h - k), V2i(k, h - k)};
  for (int i = 0; i < 4; ++i) {
    Leg leg;
    leg.a = corners[i];
    leg.b = corners[(i + 1) % 4];
    leg.half = k;
    leg.zone = add_zone(layout, leg_rect(leg), ZoneKind::kCorridor, ceiling(rng),
                        rng.integer(0, kWallFinishes - 1));
    layout.legs.push_back(leg);
  }
  // Counter-clockwise: outside is on the right of travel.
  for (int tries = 0, rooms = rng.integer(1, 3); tries < 12 && layout.rooms < rooms; ++tries)
    add_room(layout, rng, rng.integer(0, 3), -1, nullptr);
  const V2i start(w / 2, k);
  layout.path = {point(start), point(corners[1]), point(corners[2]), point(corners[3]),
                 point(corners[0]), point(start)};
  return layout;
}

}  // namespace

Layout make_layout(Style style, Rng& rng) {
  switch (style) {
    case Style::kCorridor: return corridor(rng);
    case Style::kOffice: return office(rng);
    case Style::kLoop: return loop(rng);
  }
  return {};
}

}  // namespace evg::worldgen::detail
