#pragma once
// The built structure of a floor plan: wall pieces (with the doors and posters hung on
// them), ceiling pieces, lights and pillars, in metres.
#include <string>
#include <vector>

#include "raster.hpp"

namespace evg::worldgen::detail {

/// Something hung on a wall face: a closed door or a poster.
struct WallFeature {
  enum class Kind { kNone, kDoor, kPoster };
  Kind kind = Kind::kNone;
  double at_m = 0.0;      ///< door: centre along the piece from its first point
  bool left = true;       ///< door: on the face left of the piece's direction
  Vec2 position{0, 0};    ///< poster: origin [m]
  double yaw_deg = 0.0;   ///< poster
  double base_m = 1.0;    ///< poster: bottom above the floor
};

struct WallPiece {
  Vec2 a, b;            ///< centre line [m]
  double thickness_m = 0.1;
  int finish = 0;       ///< wall finish (the zone it faces)
  WallFeature feature;
};

struct CeilingPiece {
  Vec2 lo, hi;  ///< [m]
  double height_m = 2.5;
};

struct Pillar {
  Vec2 position{0, 0};
  double radius_m = 0.15;  ///< to the corners
  int sides = 8;
  double height_m = 2.5;
};

struct Structure {
  Vec2 lo, hi;  ///< the floor slab [m]
  double top_m = 2.6;  ///< walls and ceiling slabs reach up to here
  double max_ceiling_m = 2.5;
  std::vector<WallPiece> walls;
  std::vector<CeilingPiece> ceilings;
  std::vector<Vec3> lights;
  std::vector<Pillar> pillars;
};

/// Distance from a point to the path polyline [m].
[[nodiscard]] double distance_to_path(const std::vector<Vec2>& path, const Vec2& p);

/// Builds the structure; doors, posters and pillars are drawn from `rng`, pillars kept at
/// least `clearance_m` (plus their radius) from the path.
[[nodiscard]] Structure make_structure(const Layout& layout, const Raster& raster, Rng& rng,
                                       double clearance_m);

}  // namespace evg::worldgen::detail
