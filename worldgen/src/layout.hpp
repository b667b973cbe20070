#pragma once
// The floor plan of a generated world: axis-aligned zones (corridor legs, side branches,
// rooms, doorways) on a 5 cm lattice, and the path through them.
#include <vector>

#include "evg/core/pose.hpp"
#include "evg/worldgen/generate.hpp"
#include "rng.hpp"

namespace evg::worldgen::detail {

constexpr double kUnit = 0.05;  ///< lattice step [m]
constexpr int kWallUnits = 2;   ///< wall thickness: 10 cm

/// Half-open rectangle of lattice cells [x0, x1) x [y0, y1).
struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] bool empty() const { return x1 <= x0 || y1 <= y0; }
  [[nodiscard]] Rect grown(int by) const { return {x0 - by, y0 - by, x1 + by, y1 + by}; }
  [[nodiscard]] bool overlaps(const Rect& o) const {
    return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
  }
};

enum class ZoneKind { kCorridor, kBranch, kRoom, kDoorway };

struct Zone {
  Rect rect;
  ZoneKind kind = ZoneKind::kCorridor;
  double ceiling_m = 2.5;  ///< above the floor
  int wall_material = 0;   ///< index into the wall finishes (scene_writer.cpp)
};

/// A corridor leg: its centre line (lattice points) and half width, in lattice units.
struct Leg {
  Eigen::Vector2i a, b;
  int half = 16;
  int zone = 0;
};

struct Layout {
  std::vector<Zone> zones;
  std::vector<Leg> legs;
  std::vector<Vec2> path;  ///< waypoints [m]
  int rooms = 0;
};

/// A floor plan of the style, or an empty one (no zones) when this draw could not place one.
[[nodiscard]] Layout make_layout(Style style, Rng& rng);

/// Lattice units to metres.
[[nodiscard]] inline double metres(int units) { return units * kUnit; }

}  // namespace evg::worldgen::detail
