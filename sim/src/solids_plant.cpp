// Procedural potted plant: leaves spiral up the stem at the golden angle with seeded jitter,
// some drooping, so that views from knee height see both their lit tops and dark undersides.
#include <cmath>

#include "evg/core/error.hpp"
#include "evg/sim/scene_noise.hpp"
#include "evg/sim/scene_solids.hpp"

namespace evg::sim {
namespace {

constexpr double kGoldenAngle = 2.399963229728653;  // [rad]

void validate_plant(const PlantParams& p) {
  if (!(p.pot_radius_m > 0.01)) throw InputError("", 0, "pot_radius_m", "must be > 0.01 m");
  if (!(p.pot_height_m > 0.01)) throw InputError("", 0, "pot_height_m", "must be > 0.01 m");
  if (!(p.height_m > p.pot_height_m + 0.05))
    throw InputError("", 0, "height_m", "must exceed pot_height_m by at least 0.05 m");
  if (p.leaves < 1 || p.leaves > 2000) throw InputError("", 0, "leaves", "must be in [1, 2000]");
  if (!(p.leaf_length_m > 0.01)) throw InputError("", 0, "leaf_length_m", "must be > 0.01 m");
  if (!(p.leaf_width_m > 0.005)) throw InputError("", 0, "leaf_width_m", "must be > 0.005 m");
  if (!(p.leaf_thickness_m > 0.0005))
    throw InputError("", 0, "leaf_thickness_m", "must be > 0.0005 m");
}

/// One leaf: a kite (widest 40% out) in its local x-y plane, local x pointing away from the stem.
Mesh make_leaf(const PlantParams& p, double length, const Pose& T_world_leaf) {
  const double w = p.leaf_width_m / 2, t = p.leaf_thickness_m / 2;
  const std::vector<Vec2> kite = {Vec2(0, 0), Vec2(0.4 * length, -w), Vec2(length, 0),
                                  Vec2(0.4 * length, w)};
  return make_prism(kite, -t, t, T_world_leaf);
}

}  // namespace

PlantMeshes make_plant(const PlantParams& p, double z0) {
  validate_plant(p);
  PlantMeshes plant;
  plant.pot = make_ngon_prism(p.position, p.pot_radius_m * 0.75, 8, z0, z0 + p.pot_height_m, 0.0,
                              1.0 / 0.75);
  const double stem_radius = 0.012;
  const double stem_base = z0 + p.pot_height_m - 0.01;  // rooted just inside the pot
  plant.stem = make_ngon_prism(p.position, stem_radius, 6, stem_base, z0 + p.height_m);
  HashRandom random(hash64(p.seed) ^ 0x5eedf00dull);
  const double first = z0 + p.pot_height_m + 0.05, last = z0 + p.height_m - 0.02;
  for (int k = 0; k < p.leaves; ++k) {
    const double along = p.leaves == 1 ? 1.0 : double(k) / (p.leaves - 1);
    const double z = first + along * (last - first) + random.uniform(-0.02, 0.02);
    const double azimuth = kGoldenAngle * k + random.uniform(-0.3, 0.3);
    // Positive pitch looks down (docs/conventions.md): lower leaves droop more.
    const double pitch = random.uniform(-0.5, 0.2) + 0.5 * (1.0 - along);
    const double roll = random.uniform(-0.4, 0.4);
    const double length = p.leaf_length_m * random.uniform(0.7, 1.15) * (1.1 - 0.4 * along);
    const Vec3 base(p.position.x(), p.position.y(), std::min(z, last));
    Pose T_world_leaf = make_pose(base, azimuth, pitch, roll);
    T_world_leaf.translation() += T_world_leaf.linear() * Vec3(stem_radius * 0.5, 0, 0);
    append_mesh(plant.leaves, make_leaf(p, length, T_world_leaf));
  }
  return plant;
}

}  // namespace evg::sim
