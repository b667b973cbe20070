// Bodies dropped onto a floor and onto each other come to rest where geometry says they must.
#include "evg/physics/settle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "physics_scenes.hpp"

namespace evg::physics {
namespace {

using testing::box_body;
using testing::box_corners;
using testing::box_part;
using testing::floor_slab;

constexpr double kPenetrationLimit = 0.002;  // issue 12: interpenetration under 2 mm

/// Penetration depth of two boxes (centre poses, half extents) by the separating axis test:
/// the least overlap over the 15 candidate axes, 0 when some axis separates them. Independent
/// of Bullet.
double box_box_penetration(const Pose& A, const Vec3& ha, const Pose& B, const Vec3& hb) {
  std::vector<Vec3> axes;
  for (int i = 0; i < 3; ++i) axes.push_back(A.linear().col(i)), axes.push_back(B.linear().col(i));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Vec3 c = A.linear().col(i).cross(B.linear().col(j));
      if (c.norm() > 1e-6) axes.push_back(c.normalized());
    }
  const Vec3 d = B.translation() - A.translation();
  double least = 1e9;
  for (const Vec3& L : axes) {
    double ra = 0, rb = 0;
    for (int i = 0; i < 3; ++i) {
      ra += ha[i] * std::abs(A.linear().col(i).dot(L));
      rb += hb[i] * std::abs(B.linear().col(i).dot(L));
    }
    least = std::min(least, ra + rb - std::abs(d.dot(L)));
  }
  return std::max(0.0, least);
}

/// How far the box's lowest corner lies below z = 0 (0 when none does).
double below_floor(const Pose& T, const Vec3& half) {
  double lowest = 1e9;
  for (const Vec3& c : box_corners(half)) lowest = std::min(lowest, (T * c).z());
  return std::max(0.0, -lowest);
}

/// Angle between the body's axis `axis` and world up or down [rad].
double tilt_from_vertical(const Pose& T, int axis) {
  return std::acos(std::min(1.0, std::abs(T.linear().col(axis).z())));
}

void expect_at_rest(const SettleResult& r, const SettleParams& p = {}) {
  EXPECT_TRUE(r.at_rest) << "steps " << r.steps;
  EXPECT_LT(r.max_linear_m_s, p.rest_linear_m_s);
  EXPECT_LT(r.max_angular_rad_s, p.rest_angular_rad_s);
  EXPECT_LT(r.steps, p.max_steps);
  EXPECT_LT(r.max_penetration_m, kPenetrationLimit);
}

TEST(Settle, BoxesDroppedOnTheFloorRestOnItWithoutOverlap) {
  std::vector<Body> bodies;
  std::vector<Vec3> halves = {
      {0.1, 0.1, 0.1}, {0.2, 0.15, 0.05}, {0.05, 0.05, 0.05}, {0.3, 0.1, 0.08}, {0.12, 0.12, 0.2}};
  for (std::size_t i = 0; i < halves.size(); ++i)
    bodies.push_back(box_body("box" + std::to_string(i), halves[i],
                              make_pose(Vec3(-1.6 + 0.8 * i, 0.1 * i, 0.3 + 0.1 * i), 0.3 * i)));
  const SettleResult r = settle({floor_slab()}, bodies);
  expect_at_rest(r);
  ASSERT_EQ(r.T_world_body.size(), bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Pose& T = r.T_world_body[i];
    EXPECT_NEAR(T.translation().z(), halves[i].z(), kPenetrationLimit) << bodies[i].name;
    EXPECT_LT(below_floor(T, halves[i]), kPenetrationLimit) << bodies[i].name;
    EXPECT_LT(tilt_from_vertical(T, 2), 0.01) << bodies[i].name;
    // Dropped straight down without tilt: it lands (nearly) where it was.
    EXPECT_NEAR((T.translation() - bodies[i].T_world_body.translation()).head<2>().norm(), 0.0,
                0.01);
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_LT(box_box_penetration(T, halves[i], r.T_world_body[j], halves[j]), kPenetrationLimit);
  }
}

TEST(Settle, AStackOfBoxesSettlesOnTopOfEachOtherAtTheKnownHeights) {
  // Three 0.4 x 0.4 x 0.2 m slabs dropped with gaps, each a little off the one below.
  const Vec3 half(0.2, 0.2, 0.1);
  std::vector<Body> bodies;
  for (int i = 0; i < 3; ++i)
    bodies.push_back(box_body("slab" + std::to_string(i), half,
                              make_pose(Vec3(0.03 * i, -0.02 * i, 0.15 + 0.3 * i), 0.1 * i)));
  const SettleResult r = settle({floor_slab()}, bodies);
  expect_at_rest(r);
  for (int i = 0; i < 3; ++i) {
    const Pose& T = r.T_world_body[std::size_t(i)];
    EXPECT_NEAR(T.translation().z(), 0.1 + 0.2 * i, 0.003) << "slab " << i;
    EXPECT_LT(tilt_from_vertical(T, 2), 0.01) << "slab " << i;
    EXPECT_NEAR(T.translation().x(), 0.03 * i, 0.01) << "slab " << i;
    for (int j = 0; j < i; ++j)
      EXPECT_LT(box_box_penetration(T, half, r.T_world_body[std::size_t(j)], half),
                kPenetrationLimit);
  }
}

TEST(Settle, ABoxDroppedTiltedLandsFlatOnItsBigFace) {
  const Vec3 half(0.15, 0.1, 0.05);
  const Body box = box_body("tilted", half, make_pose(Vec3(0, 0, 0.4), 0.5, 0.25, 0.35));
  const SettleResult r = settle({floor_slab()}, {box});
  expect_at_rest(r);
  const Pose& T = r.T_world_body[0];
  EXPECT_LT(tilt_from_vertical(T, 2), 0.01);  // its short axis is vertical: face down
  EXPECT_NEAR(T.translation().z(), half.z(), kPenetrationLimit);
  EXPECT_LT(below_floor(T, half), kPenetrationLimit);
}

TEST(Settle, AConvexHullOfACubesMeshBehavesLikeTheBox) {
  const Vec3 half(0.1, 0.1, 0.1);
  std::vector<Eigen::Vector3f> mesh;
  for (const Vec3& c : box_corners(half)) mesh.push_back(c.cast<float>());
  // Face centres too: they lie on the hull's faces and must not change it.
  for (int a = 0; a < 3; ++a)
    for (double s : {-1.0, 1.0}) mesh.push_back((s * half[a] * Vec3::Unit(a)).cast<float>());
  const ConvexPart cube = hull_part(mesh);
  EXPECT_EQ(cube.points.size(), 8u);
  const auto as_hull = [&](Body b) {
    b.parts = {cube};
    return b;
  };
  // Dropped straight, hull and box land alike; dropped tilted, the hull lands on a face.
  const Body straight = box_body("box", half, make_pose(Vec3(0, 0, 0.3), 0.4));
  const SettleResult box = settle({floor_slab()}, {straight});
  const SettleResult hull = settle({floor_slab()}, {as_hull(straight)});
  const SettleResult tilted =
      settle({floor_slab()},
             {as_hull(box_body("tilted", half, make_pose(Vec3(0, 0, 0.35), 0.2, 0.3, -0.2)))});
  for (const SettleResult* r : {&box, &hull, &tilted}) expect_at_rest(*r);
  const Pose &B = box.T_world_body[0], &H = hull.T_world_body[0], &T = tilted.T_world_body[0];
  EXPECT_NEAR(B.translation().z(), 0.1, kPenetrationLimit);
  EXPECT_NEAR(H.translation().z(), 0.1, kPenetrationLimit);
  EXPECT_LT((H.translation() - B.translation()).norm(), 0.005);
  EXPECT_LT(rotation_angle(H.linear().transpose() * B.linear()), 0.01);
  double tilt = 1.0;  // a cube lands on some face: one of its axes is vertical
  for (int a = 0; a < 3; ++a) tilt = std::min(tilt, tilt_from_vertical(T, a));
  EXPECT_LT(tilt, 0.01);
  EXPECT_NEAR(T.translation().z(), 0.1, kPenetrationLimit);
  EXPECT_LT(below_floor(T, half), kPenetrationLimit);
}

/// A chair: a seat on four legs and a back, as one body of six boxes, 4 kg.
Body chair(const Pose& T_world_body) {
  Body c;
  c.name = "chair";
  c.mass_kg = 4.0;
  c.T_world_body = T_world_body;
  c.parts.push_back(box_part(Vec3(0.2, 0.2, 0.02), make_pose(Vec3(0, 0, 0.45), 0)));  // seat
  for (double x : {-0.17, 0.17})
    for (double y : {-0.17, 0.17})
      c.parts.push_back(box_part(Vec3(0.02, 0.02, 0.215), make_pose(Vec3(x, y, 0.215), 0)));
  c.parts.push_back(box_part(Vec3(0.02, 0.2, 0.2), make_pose(Vec3(-0.18, 0, 0.67), 0)));  // back
  return c;
}

TEST(Settle, AChairOfSixBoxesStandsOnItsLegs) {
  // Body frame at the feet: standing, the frame's origin is on the floor.
  const SettleResult r = settle({floor_slab()}, {chair(make_pose(Vec3(1, 2, 0.2), 0.7))});
  expect_at_rest(r);
  const Pose& T = r.T_world_body[0];
  EXPECT_NEAR(T.translation().z(), 0.0, kPenetrationLimit);
  EXPECT_LT(tilt_from_vertical(T, 2), 0.01);
  EXPECT_NEAR((T.translation() - Vec3(1, 2, 0)).norm(), 0.0, 0.005);
}

TEST(Settle, AnUprightCylinderStandsOnItsEndAndAThinOpenShelfHoldsABox) {
  ConvexPart cylinder;
  cylinder.kind = ConvexPart::Kind::kCylinder;
  cylinder.radius_m = 0.15;
  cylinder.height_m = 0.5;
  Body bin = box_body("bin", Vec3::Ones(), make_pose(Vec3(0, 0, 0.4), 0));
  bin.parts = {cylinder};
  // A shelf of no thickness (two triangles) half a metre up.
  const StaticMesh shelf =
      testing::quad_mesh("shelf", Vec3(1, -0.5, 0.5), Vec3(1, 0, 0), Vec3(0, 1, 0));
  const Vec3 half(0.1, 0.1, 0.05);
  const Body box = box_body("box", half, make_pose(Vec3(1.5, 0, 0.8), 0.3));
  const SettleResult r = settle({floor_slab(), shelf}, {bin, box});
  expect_at_rest(r);
  EXPECT_NEAR(r.T_world_body[0].translation().z(), 0.25, kPenetrationLimit);
  EXPECT_LT(tilt_from_vertical(r.T_world_body[0], 2), 0.01);
  EXPECT_NEAR(r.T_world_body[1].translation().z(), 0.5 + half.z(), kPenetrationLimit);
}

TEST(Settle, SmallFastBodiesDoNotPassThroughAThinShelf) {
  // 1 cm cubes dropped from 3 m onto a zero-thickness shelf meet it at 7.7 m/s: 3.2 cm a step,
  // three times their size, so at most of these drop heights a step carries them from above
  // the shelf to below it without touching it (seven of the eight fell through the shelf, six
  // through the floor slab too, before the sweep's allowance was cut to 1 mm).
  const StaticMesh shelf =
      testing::quad_mesh("shelf", Vec3(-1, -0.5, 0.5), Vec3(2, 0, 0), Vec3(0, 1, 0));
  const Vec3 half(0.005, 0.005, 0.005);
  std::vector<Body> dice;
  for (int i = 0; i < 8; ++i)
    dice.push_back(box_body("die" + std::to_string(i), half,
                            make_pose(Vec3(-0.7 + 0.2 * i, 0, 3.5 + 0.004 * i), 0)));
  const SettleResult r = settle({floor_slab(), shelf}, dice);
  expect_at_rest(r);
  for (std::size_t i = 0; i < dice.size(); ++i)
    EXPECT_NEAR(r.T_world_body[i].translation().z(), 0.5 + half.z(), kPenetrationLimit) << i;
}

/// A mixed set: boxes, a chair, cylinders and a 64-point hull, partly dropped onto each other.
std::vector<Body> clutter() {
  std::vector<Body> bodies;
  for (int i = 0; i < 6; ++i)
    bodies.push_back(
        box_body("box" + std::to_string(i), Vec3(0.12, 0.1, 0.08),
                 make_pose(Vec3(0.05 * i, 0.03 * i, 0.2 + 0.25 * i), 0.4 * i, 0.1 * i, 0.05)));
  bodies.push_back(chair(make_pose(Vec3(1.2, 0, 0.1), 0.3, 0.05)));
  ConvexPart cylinder;
  cylinder.kind = ConvexPart::Kind::kCylinder;
  cylinder.radius_m = 0.1;
  cylinder.height_m = 0.3;
  Body bin = box_body("bin", Vec3::Ones(), make_pose(Vec3(-1, 0.5, 0.4), 0, 0.2));
  bin.parts = {cylinder};
  bodies.push_back(bin);
  std::vector<Eigen::Vector3f> blob;  // a lumpy ellipsoid of 400 vertices
  for (int i = 0; i < 400; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / 400, r = std::sqrt(1 - z * z), a = 2.39996 * i;
    blob.emplace_back(float(0.2 * r * std::cos(a)), float(0.12 * r * std::sin(a)),
                      float(0.1 * z * (1 + 0.1 * std::sin(5 * a))));
  }
  Body rock = box_body("rock", Vec3::Ones(), make_pose(Vec3(-1, -0.6, 0.5), 0.2, 0.4, 0.3));
  rock.parts = {hull_part(blob, 64)};
  bodies.push_back(rock);
  return bodies;
}

TEST(Settle, TwoRunsOfTheSameInputGiveBitIdenticalPoses) {
  const std::vector<StaticMesh> statics = {
      floor_slab(), testing::box_mesh("wall", Vec3(-2, 1, 0), Vec3(2, 1.1, 2))};
  const SettleResult a = settle(statics, clutter()), b = settle(statics, clutter());
  expect_at_rest(a);
  ASSERT_EQ(a.T_world_body.size(), b.T_world_body.size());
  EXPECT_EQ(a.steps, b.steps);
  for (std::size_t i = 0; i < a.T_world_body.size(); ++i)
    EXPECT_TRUE(a.T_world_body[i].matrix() == b.T_world_body[i].matrix()) << i;
  // Something actually moved: the stacked boxes fell.
  EXPECT_LT(a.T_world_body[5].translation().z(), 1.0);
  for (const Pose& T : a.T_world_body) EXPECT_GT(T.translation().z(), -0.001);
}

TEST(Settle, ABodyThatCannotLandIsNotAtRest) {
  // No floor: the box falls for the whole run.
  SettleParams p;
  p.max_steps = 120;
  const SettleResult r =
      settle({}, {box_body("falling", Vec3(0.1, 0.1, 0.1), Pose::Identity())}, p);
  EXPECT_FALSE(r.at_rest);
  EXPECT_EQ(r.steps, 120);
  // Over the last rest window (0.25 s to 0.5 s of the fall) its mean speed was g x 0.375 s.
  EXPECT_NEAR(r.max_linear_m_s, 9.81 * 0.375, 0.03);
}

}  // namespace
}  // namespace evg::physics
