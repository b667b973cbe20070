#pragma once
// Clutter: boxes (some stacked), chairs, bins, benches and plants, placed clear of the path
// and the walls, dropped from above their spots and settled by physics (evg::physics).
#include <string>
#include <vector>

#include "evg/physics/bodies.hpp"
#include "structure.hpp"

namespace evg::worldgen::detail {

struct ClutterItem {
  enum class Kind { kBox, kChair, kBin, kBench, kPlant };
  Kind kind = Kind::kBox;
  std::string name;
  Vec3 size{0.4, 0.4, 0.4};  ///< box edges [m]
  double plant_height_m = 1.0;
  int plant_seed = 1;
  Pose T_world_body = Pose::Identity();  ///< drop pose, then the settled pose
};

/// Collision shapes of the model-file clutter, in each model's own frame (one convex hull per
/// mesh of the file: a decomposition along the model's own parts).
struct ClutterShapes {
  std::vector<physics::ConvexPart> bin, bench, plant_pot;
};

/// Reads the bin and bench models under `assets_dir` and builds a plant's pot.
[[nodiscard]] ClutterShapes load_clutter_shapes(const std::string& assets_dir);

/// Draws the clutter of a world: spots on open floor away from walls, doorways, pillars and
/// the path (at least `clearance_m` plus the item's reach), each with its drop pose.
[[nodiscard]] std::vector<ClutterItem> draw_clutter(const Layout& layout, const Raster& raster,
                                                    const Structure& structure, Rng& rng,
                                                    double clearance_m);

/// The rigid body of an item, at its current pose.
[[nodiscard]] physics::Body body_of(const ClutterItem& item, const ClutterShapes& shapes);

}  // namespace evg::worldgen::detail
