#include "clutter.hpp"

#include <algorithm>
#include <cmath>

#include "evg/physics/settle.hpp"
#include "evg/sim/scene_mesh_loader.hpp"
#include "evg/sim/scene_solids.hpp"

namespace evg::worldgen::detail {
namespace {

using Kind = ClutterItem::Kind;

constexpr double kDeg = M_PI / 180.0;

physics::ConvexPart box_part(const Vec3& size, const Pose& T_body_centre) {
  physics::ConvexPart p;
  p.kind = physics::ConvexPart::Kind::kBox;
  p.half_extents = size / 2;
  p.T_body_part = T_body_centre;
  return p;
}

std::vector<physics::ConvexPart> model_hulls(const std::string& path) {
  const sim::LoadedModel model = sim::load_model(path, sim::ModelPlacement{});
  std::vector<physics::ConvexPart> parts;
  for (const sim::Mesh& m : model.meshes) parts.push_back(physics::hull_part(m.vertices));
  return parts;
}

/// How far an item reaches from its spot in the floor plan [m].
double reach(const ClutterItem& item) {
  switch (item.kind) {
    case Kind::kBox: return 0.5 * std::hypot(item.size.x(), item.size.y());
    case Kind::kChair: return 0.32;
    case Kind::kBin: return 0.19;
    case Kind::kBench: return 0.64;
    case Kind::kPlant: return 0.45;  // the leaves
  }
  return 0.5;
}

/// Height of an item's top above its origin, upright [m].
double top(const ClutterItem& item) {
  switch (item.kind) {
    case Kind::kBox: return item.size.z();
    case Kind::kChair: return 0.87;
    case Kind::kBin: return 0.5;
    case Kind::kBench: return 0.47;
    case Kind::kPlant: return 0.28;
  }
  return 0.5;
}

double snap(double v, double step) { return std::round(v / step) * step; }

ClutterItem draw_item(Rng& rng, int index) {
  ClutterItem item;
  const double roll = rng.uniform();
  item.kind = roll < 0.4    ? Kind::kBox
              : roll < 0.6  ? Kind::kChair
              : roll < 0.75 ? Kind::kBin
              : roll < 0.85 ? Kind::kBench
                            : Kind::kPlant;
  static const char* const kNames[] = {"box", "chair", "bin", "bench", "plant"};
  item.name = std::string(kNames[int(item.kind)]) + "_" + std::to_string(index);
  item.size = Vec3(snap(rng.uniform(0.2, 0.6), 0.01), snap(rng.uniform(0.2, 0.6), 0.01),
                   snap(rng.uniform(0.15, 0.6), 0.01));
  item.plant_height_m = snap(rng.uniform(0.7, 1.3), 0.01);
  item.plant_seed = rng.integer(1, 1000);
  return item;
}

/// The drop pose: above the spot, turned at random, tipped a little (boxes more), high enough
/// that no corner starts below the floor or inside what it is dropped onto.
Pose drop_pose(const ClutterItem& item, Rng& rng, const Vec2& xy, double floor_z) {
  const double max_tilt = item.kind == Kind::kBox ? 20.0 : 4.0;
  const double yaw = rng.uniform(-180.0, 180.0) * kDeg;
  const double pitch = rng.uniform(-max_tilt, max_tilt) * kDeg;
  const double roll = rng.uniform(-max_tilt, max_tilt) * kDeg;
  const double lift = rng.uniform(0.05, 0.25) +
                      (reach(item) + top(item)) * std::sin(std::max(std::abs(pitch), std::abs(roll)));
  return make_pose(Vec3(xy.x(), xy.y(), floor_z + lift), yaw, pitch, roll);
}

}  // namespace

ClutterShapes load_clutter_shapes(const std::string& assets_dir) {
  ClutterShapes s;
  s.bin = model_hulls(assets_dir + "/bin.ply");
  s.bench = model_hulls(assets_dir + "/bench.obj");
  sim::PlantParams plant;
  plant.position = Vec2(0, 0);
  s.plant_pot.push_back(physics::hull_part(sim::make_plant(plant, 0.0).pot.vertices));
  return s;
}

std::vector<ClutterItem> draw_clutter(const Layout& layout, const Raster& raster,
                                      const Structure& structure, Rng& rng, double clearance_m) {
  std::vector<ClutterItem> items;
  std::vector<std::pair<Vec2, double>> taken;  // spot, reach
  for (const Pillar& p : structure.pillars) taken.push_back({p.position, p.radius_m});
  const int wanted = rng.integer(6, 14);
  for (int tries = 0; tries < 200 && int(items.size()) < wanted; ++tries) {
    ClutterItem item = draw_item(rng, int(items.size()));
    const Zone& zone = layout.zones[std::size_t(rng.integer(0, int(layout.zones.size()) - 1))];
    if (zone.kind == ZoneKind::kDoorway) continue;
    const double r = reach(item);
    const Vec2 lo(metres(zone.rect.x0) + r + 0.1, metres(zone.rect.y0) + r + 0.1);
    const Vec2 hi(metres(zone.rect.x1) - r - 0.1, metres(zone.rect.y1) - r - 0.1);
    if (!(lo.array() < hi.array()).all()) continue;
    const Vec2 xy(snap(rng.uniform(lo.x(), hi.x()), 0.01), snap(rng.uniform(lo.y(), hi.y()), 0.01));
    if (distance_to_path(layout.path, xy) < clearance_m + r + 0.15) continue;
    bool clear = true;
    for (const auto& [spot, other] : taken) clear = clear && (spot - xy).norm() > r + other + 0.05;
    // Every lattice cell under its reach is open floor (no wall, no doorway).
    const int x0 = int(std::floor((xy.x() - r - 0.05) / kUnit)), x1 = int(std::ceil((xy.x() + r + 0.05) / kUnit));
    const int y0 = int(std::floor((xy.y() - r - 0.05) / kUnit)), y1 = int(std::ceil((xy.y() + r + 0.05) / kUnit));
    for (int y = y0; y < y1 && clear; ++y)
      for (int x = x0; x < x1 && clear; ++x) {
        const int z = raster.zone_at(x, y);
        clear = z >= 0 && layout.zones[std::size_t(z)].kind != ZoneKind::kDoorway;
      }
    if (!clear) continue;
    taken.push_back({xy, r});
    item.T_world_body = drop_pose(item, rng, xy, 0.0);
    items.push_back(item);
    // Now and then a smaller box dropped onto a box.
    if (item.kind == Kind::kBox && rng.chance(0.35) && int(items.size()) < wanted) {
      ClutterItem upper = draw_item(rng, int(items.size()));
      upper.kind = Kind::kBox;
      upper.name = "box_" + std::to_string(items.size());
      upper.size = Vec3(snap(item.size.x() * rng.uniform(0.5, 0.9), 0.01),
                        snap(item.size.y() * rng.uniform(0.5, 0.9), 0.01),
                        snap(rng.uniform(0.15, 0.4), 0.01));
      const Vec2 nudge(snap(rng.uniform(-0.03, 0.03), 0.01), snap(rng.uniform(-0.03, 0.03), 0.01));
      upper.T_world_body = drop_pose(upper, rng, xy + nudge, 0.0);
      upper.T_world_body.translation().z() += item.T_world_body.translation().z() +
                                              item.size.norm();
      items.push_back(upper);
    }
  }
  return items;
}

physics::Body body_of(const ClutterItem& item, const ClutterShapes& shapes) {
  physics::Body body;
  body.name = item.name;
  body.T_world_body = item.T_world_body;
  switch (item.kind) {
    case Kind::kBox:
      body.parts.push_back(box_part(item.size, make_pose(Vec3(0, 0, item.size.z() / 2), 0.0)));
      // Cardboard with something in it: 150 kg/m^3.
      body.mass_kg = 150.0 * item.size.prod();
      break;
    case Kind::kChair:
      for (const sim::BoxPart& b : sim::chair_boxes(sim::ChairParams{}))
        body.parts.push_back(box_part(b.size, b.T_solid_box));
      body.mass_kg = 5.0;
      break;
    case Kind::kBin:
      body.parts = shapes.bin;
      body.mass_kg = 2.0;
      break;
    case Kind::kBench:
      body.parts = shapes.bench;
      body.mass_kg = 15.0;
      break;
    case Kind::kPlant:
      body.parts = shapes.plant_pot;
      body.mass_kg = 6.0;
      break;
  }
  return body;
}

}  // namespace evg::worldgen::detail
