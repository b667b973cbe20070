#pragma once
// Parametric solids as closed triangle meshes: outward, counter-clockwise winding, every edge
// shared by exactly two triangles, `Mesh::solid = true`. Bad parameters throw evg::InputError
// with an empty file and the offending key; the scene parser adds the file and line.
#include <cstdint>
#include <vector>

#include "evg/sim/world.hpp"

namespace evg::sim {

/// Prism over a convex polygon of the local x-y plane (either winding), from local z0 to z1,
/// with the top face scaled by `top_scale` about the polygon's centroid (1: straight sides).
[[nodiscard]] Mesh make_prism(const std::vector<Vec2>& polygon, double z0, double z1,
                              const Pose& T_world_local = Pose::Identity(), double top_scale = 1.0);

/// Box of edge lengths `size` centred on the origin of `T_world_box`.
[[nodiscard]] Mesh make_box(const Vec3& size, const Pose& T_world_box);

/// Regular n-gon prism standing on z0 (pillars, pots); `radius` is to the corners.
[[nodiscard]] Mesh make_ngon_prism(const Vec2& centre, double radius, int sides, double z0,
                                   double z1, double yaw_rad = 0.0, double top_scale = 1.0);

/// Walls along a polyline of centre-line points, `thickness` wide, from z0 to z1: one closed
/// prism (one mesh) per segment, with mitred joints so that neighbours meet face to face.
[[nodiscard]] std::vector<Mesh> make_wall(const std::vector<Vec2>& points, bool closed,
                                          double thickness, double z0, double z1);

/// Where a door sits: on segment (a, b) of a wall's centre line.
struct DoorParams {
  double at_m = 0.5;          ///< door centre, distance from a along the segment [m]
  double width_m = 0.9;       ///< [m]
  double height_m = 2.05;     ///< [m]
  double thickness_m = 0.03;  ///< how far the door stands proud of the wall face [m]
  bool left_side = true;      ///< on the face to the left of a -> b (seen from above)
};

/// A thin box standing on z0 against the wall face (touching it, not inside it).
[[nodiscard]] Mesh make_door(const Vec2& a, const Vec2& b, double wall_thickness,
                             const DoorParams& door, double z0);

/// A chair: four legs, a seat and a back, as separate boxes. Chair frame: origin on the floor
/// under the seat's centre, x forward (the side one sits down from), z up; the back at -x.
struct ChairParams {
  double seat_width_m = 0.44;   ///< along y [m]
  double seat_depth_m = 0.42;   ///< along x [m]
  double seat_height_m = 0.45;  ///< top of the seat above the floor [m]
  double back_height_m = 0.42;  ///< back above the seat [m]
  double board_m = 0.04;        ///< seat and back thickness, leg width [m]
};

/// One box of a compound solid: edge lengths and where its centre sits in the solid's frame.
struct BoxPart {
  Vec3 size;
  Pose T_solid_box;
};

/// The chair's boxes in the chair frame (legs, seat, back); throws evg::InputError for a
/// non-positive or self-contradicting size (legs wider than the seat).
[[nodiscard]] std::vector<BoxPart> chair_boxes(const ChairParams& chair);

/// A potted plant: tapered octagonal pot, a stem, and many leaves. Leaves are thin closed
/// solids (two faces back to back) so that up and down faces have unambiguous normals.
struct PlantParams {
  Vec2 position{0, 0};         ///< stem axis, world x-y [m]
  double pot_radius_m = 0.14;  ///< at the pot's top rim [m]
  double pot_height_m = 0.28;  ///< [m]
  double height_m = 1.0;       ///< top of the stem above z0 [m]
  int leaves = 48;
  double leaf_length_m = 0.22;      ///< [m]
  double leaf_width_m = 0.08;       ///< [m]
  double leaf_thickness_m = 0.004;  ///< [m]
  std::uint64_t seed = 1;           ///< leaf placement
};

struct PlantMeshes {
  Mesh pot, stem, leaves;  ///< materials left at 0: the caller assigns them
};

[[nodiscard]] PlantMeshes make_plant(const PlantParams& p, double z0);

/// Every edge (vertices welded by position) used exactly twice, in opposite directions.
[[nodiscard]] bool is_closed(const Mesh& mesh);

/// Signed volume [m^3]: positive when the winding is outward.
[[nodiscard]] double signed_volume(const Mesh& mesh);

/// Appends `part`'s vertices and triangles (and uvs, if both have them) to `mesh`.
void append_mesh(Mesh& mesh, const Mesh& part);

}  // namespace evg::sim
