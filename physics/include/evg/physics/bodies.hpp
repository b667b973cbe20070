#pragma once
// Rigid bodies and fixed world geometry for the physics stage (docs/physics.md). World frame:
// z up, metres (docs/conventions.md). No Bullet type appears here.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "evg/core/pose.hpp"

namespace evg::physics {

/// One convex piece of a body, in the body's frame.
struct ConvexPart {
  enum class Kind { kBox, kCylinder, kHull };
  Kind kind = Kind::kBox;
  Vec3 half_extents{0.1, 0.1, 0.1};       ///< kBox [m]
  double radius_m = 0.1, height_m = 0.2;  ///< kCylinder: axis along the part's z, centred
  std::vector<Vec3> points;               ///< kHull: points in the part frame [m]
  Pose T_body_part = Pose::Identity();
};

/// One rigid body made of convex parts; its mass spreads over the parts by volume.
struct Body {
  std::string name;
  std::vector<ConvexPart> parts;
  double mass_kg = 1.0;
  Pose T_world_body = Pose::Identity();  ///< where it is dropped from
};

/// Fixed world geometry (floor, walls, furniture): a triangle soup, open or closed, so thin
/// surfaces (leaves, doors) work as well as solids.
struct StaticMesh {
  std::string name;
  std::vector<Eigen::Vector3f> vertices;  ///< world frame [m]
  std::vector<Eigen::Vector3i> triangles;
};

/// Throws evg::InputError (file "body <name>", key = the field, e.g. "parts[1].radius_m") for
/// a body without parts, a non-positive or non-finite mass or size, a hull of fewer than four
/// points or a non-finite pose.
void validate(const Body& body);

/// Throws evg::InputError (file "static mesh <name>") for a non-finite vertex or a triangle
/// whose index is out of range.
void validate(const StaticMesh& mesh);

/// Volume of a part [m^3] (hulls: of their convex hull).
[[nodiscard]] double part_volume(const ConvexPart& part);

}  // namespace evg::physics
