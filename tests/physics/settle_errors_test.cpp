// Bad bodies, meshes and parameters are refused with the body and the field named.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "evg/core/error.hpp"
#include "evg/physics/settle.hpp"
#include "physics_scenes.hpp"

namespace evg::physics {
namespace {

using testing::box_body;
using testing::floor_slab;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The message of the InputError that settling `body` on the floor throws ("" if none).
std::string refusal(const Body& body) {
  try {
    (void)settle({floor_slab()}, {body});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

Body good() { return box_body("crate", Vec3(0.1, 0.1, 0.1), make_pose(Vec3(0, 0, 0.2), 0)); }

TEST(SettleErrors, ABodyWithoutPartsIsRefusedByName) {
  Body b = good();
  b.parts.clear();
  EXPECT_EQ(refusal(b), "body 'crate': 'parts': a body needs at least one part");
}

TEST(SettleErrors, NonPositiveOrNonFiniteMassIsRefused) {
  for (double mass : {0.0, -1.0, kNaN}) {
    Body b = good();
    b.mass_kg = mass;
    EXPECT_NE(refusal(b).find("body 'crate': 'mass_kg': must be positive"), std::string::npos)
        << mass;
  }
}

TEST(SettleErrors, BadPartSizesAreRefusedNamingThePartAndField) {
  Body box = good();
  box.parts[0].half_extents = Vec3(0.1, 0.0, 0.1);
  EXPECT_NE(refusal(box).find("'parts[0].half_extents': must be positive"), std::string::npos);
  Body cyl = good();
  cyl.parts.push_back(cyl.parts[0]);
  cyl.parts[1].kind = ConvexPart::Kind::kCylinder;
  cyl.parts[1].radius_m = kNaN;
  EXPECT_NE(refusal(cyl).find("'parts[1].radius_m'"), std::string::npos);
  cyl.parts[1].radius_m = 0.1;
  cyl.parts[1].height_m = -0.2;
  EXPECT_NE(refusal(cyl).find("'parts[1].height_m'"), std::string::npos);
}

TEST(SettleErrors, FlatOrShortOrNonFiniteHullsAreRefused) {
  Body b = good();
  b.parts[0].kind = ConvexPart::Kind::kHull;
  b.parts[0].points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  EXPECT_NE(refusal(b).find("'parts[0].points': a hull needs at least four points"),
            std::string::npos);
  b.parts[0].points.push_back(Vec3(1, 1, 0));  // four, but all at z = 0
  EXPECT_NE(refusal(b).find("'parts[0].points': are coplanar"), std::string::npos);
  b.parts[0].points.push_back(Vec3(0, 0, kNaN));
  EXPECT_NE(refusal(b).find("'parts[0].points[4]': must be finite"), std::string::npos);
}

TEST(SettleErrors, NonFinitePosesAreRefused) {
  Body b = good();
  b.T_world_body.translation().x() = kNaN;
  EXPECT_NE(refusal(b).find("body 'crate': 'T_world_body': must be finite"), std::string::npos);
  b = good();
  b.parts[0].T_body_part.linear()(0, 1) = kNaN;
  EXPECT_NE(refusal(b).find("'parts[0].T_body_part': must be finite"), std::string::npos);
}

TEST(SettleErrors, AStaticMeshWithABadIndexOrVertexIsRefusedByName) {
  StaticMesh wall = testing::box_mesh("wall", Vec3(0, 0, 0), Vec3(1, 1, 1));
  wall.triangles.back() = Eigen::Vector3i(0, 1, 8);
  try {
    (void)settle({wall}, {good()});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "static mesh 'wall': 'triangles[11]': vertex index out of range [0, 8)");
  }
  wall = testing::box_mesh("wall", Vec3(0, 0, 0), Vec3(1, 1, 1));
  wall.vertices[3].y() = std::numeric_limits<float>::infinity();
  EXPECT_THROW((void)settle({wall}, {good()}), InputError);
}

TEST(SettleErrors, BadParametersAreRefused) {
  const auto refused = [](SettleParams p, const char* key) {
    try {
      (void)settle({floor_slab()}, {good()}, p);
    } catch (const InputError& e) {
      return e.key() == key;
    }
    return false;
  };
  SettleParams p;
  p.time_step_s = 0.0;
  EXPECT_TRUE(refused(p, "time_step_s"));
  p = {};
  p.max_steps = 0;
  EXPECT_TRUE(refused(p, "max_steps"));
  p = {};
  p.restitution = 1.5;
  EXPECT_TRUE(refused(p, "restitution"));
  p = {};
  p.friction = kNaN;
  EXPECT_TRUE(refused(p, "friction"));
  p = {};
  p.rest_linear_m_s = 0.0;
  EXPECT_TRUE(refused(p, "rest_linear_m_s"));
}

}  // namespace
}  // namespace evg::physics
