// Parametric solids: triangle counts, extents, closedness, outward winding, volumes.
#include "evg/sim/scene_solids.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "evg/core/error.hpp"

namespace evg::sim {
namespace {

Eigen::AlignedBox3d bounds(const Mesh& m) {
  Eigen::AlignedBox3d box;
  for (const auto& v : m.vertices) box.extend(v.cast<double>());
  return box;
}

/// For convex solids every face's normal points away from the centre.
void expect_outward(const Mesh& m) {
  Vec3 centre = Vec3::Zero();
  for (const auto& v : m.vertices) centre += v.cast<double>();
  centre /= double(m.vertices.size());
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
               c = m.vertices[t[2]].cast<double>();
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3 - centre), 0.0);
  }
}

TEST(Solids, BoxIsTwelveOutwardTrianglesWithItsVolume) {
  const Mesh box = make_box(Vec3(1, 2, 3), make_pose(Vec3(5, 6, 7), 0.0));
  EXPECT_EQ(box.triangles.size(), 12u);
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_TRUE(box.solid);
  EXPECT_TRUE(is_closed(box));
  EXPECT_NEAR(signed_volume(box), 6.0, 1e-5);
  expect_outward(box);
  const auto b = bounds(box);
  EXPECT_TRUE(b.min().isApprox(Vec3(4.5, 5, 5.5), 1e-6));
  EXPECT_TRUE(b.max().isApprox(Vec3(5.5, 7, 8.5), 1e-6));
}

TEST(Solids, RotatedBoxKeepsItsVolume) {
  const Mesh box = make_box(Vec3(0.5, 0.2, 0.1), make_pose(Vec3(1, 1, 1), 0.7, 0.3, -0.2));
  EXPECT_TRUE(is_closed(box));
  EXPECT_NEAR(signed_volume(box), 0.01, 1e-7);
  expect_outward(box);
}

TEST(Solids, NgonPrismAndFrustum) {
  for (int n : {3, 6, 8, 32}) {
    const Mesh p = make_ngon_prism(Vec2(1, 2), 0.3, n, 0.0, 2.0);
    EXPECT_EQ(p.triangles.size(), std::size_t(4 * n - 4));
    EXPECT_TRUE(is_closed(p));
    const double area = 0.5 * n * 0.09 * std::sin(2 * M_PI / n);
    EXPECT_NEAR(signed_volume(p), area * 2.0, 1e-5);
    expect_outward(p);
  }
  const Mesh f = make_ngon_prism(Vec2(0, 0), 0.1, 8, 0.0, 1.0, 0.0, 2.0);  // top 2x wider
  const double a1 = 0.5 * 8 * 0.01 * std::sin(M_PI / 4), a2 = 4 * a1;
  EXPECT_NEAR(signed_volume(f), (a1 + a2 + std::sqrt(a1 * a2)) / 3.0, 1e-6);
  EXPECT_TRUE(is_closed(f));
}

TEST(Solids, PrismAcceptsEitherWindingButNotConcave) {
  const std::vector<Vec2> cw = {Vec2(0, 0), Vec2(0, 1), Vec2(1, 1), Vec2(1, 0)};
  EXPECT_NEAR(signed_volume(make_prism(cw, 0, 1)), 1.0, 1e-6);
  const std::vector<Vec2> concave = {Vec2(0, 0), Vec2(2, 0), Vec2(1, 0.2), Vec2(1, 2)};
  EXPECT_THROW((void)make_prism(concave, 0, 1), InputError);
  EXPECT_THROW((void)make_prism(cw, 1, 1), InputError);
}

TEST(Solids, MitredWallHasExactVolumeAndMeetsAtCorners) {
  // An open L: centre line 4 + 3 m, 0.2 m thick, 2.5 m high.
  const auto wall = make_wall({Vec2(0, 0), Vec2(4, 0), Vec2(4, 3)}, false, 0.2, 0.0, 2.5);
  ASSERT_EQ(wall.size(), 2u);
  double volume = 0;
  Eigen::AlignedBox3d all;
  for (const auto& m : wall) {
    EXPECT_TRUE(is_closed(m));
    EXPECT_EQ(m.triangles.size(), 12u);
    volume += signed_volume(m);
    all.extend(bounds(m));
  }
  EXPECT_NEAR(volume, 7.0 * 0.2 * 2.5, 1e-5);  // mitres add and remove equal wedges
  EXPECT_TRUE(all.min().isApprox(Vec3(0, -0.1, 0), 1e-6));
  EXPECT_TRUE(all.max().isApprox(Vec3(4.1, 3, 2.5), 1e-6));
}

TEST(Solids, ClosedWallLoop) {
  const auto wall =
      make_wall({Vec2(0, 0), Vec2(2, 0), Vec2(2, 2), Vec2(0, 2)}, true, 0.1, 0.0, 1.0);
  ASSERT_EQ(wall.size(), 4u);
  double volume = 0;
  Eigen::AlignedBox3d all;
  for (const auto& m : wall) volume += signed_volume(m), all.extend(bounds(m));
  EXPECT_NEAR(volume, 8.0 * 0.1, 1e-5);
  EXPECT_TRUE(all.min().isApprox(Vec3(-0.05, -0.05, 0), 1e-6));
}

TEST(Solids, BadWallsAreRejected) {
  EXPECT_THROW((void)make_wall({Vec2(0, 0)}, false, 0.1, 0, 1), InputError);
  EXPECT_THROW((void)make_wall({Vec2(0, 0), Vec2(0, 0)}, false, 0.1, 0, 1), InputError);
  EXPECT_THROW((void)make_wall({Vec2(0, 0), Vec2(2, 0), Vec2(0, 0.01)}, false, 0.1, 0, 1),
               InputError);  // turns back on itself
  EXPECT_THROW((void)make_wall({Vec2(0, 0), Vec2(1, 0)}, false, -0.1, 0, 1), InputError);
}

TEST(Solids, DoorStandsProudOfTheChosenFace) {
  DoorParams d;
  d.at_m = 2.0;
  const Mesh left = make_door(Vec2(0, 0), Vec2(4, 0), 0.1, d, 0.0);
  EXPECT_TRUE(is_closed(left));
  const auto b = bounds(left);
  EXPECT_TRUE(b.min().isApprox(Vec3(1.55, 0.05, 0), 1e-6));
  EXPECT_TRUE(b.max().isApprox(Vec3(2.45, 0.08, 2.05), 1e-6));
  d.left_side = false;
  const auto r = bounds(make_door(Vec2(0, 0), Vec2(4, 0), 0.1, d, 0.0));
  EXPECT_NEAR(r.max().y(), -0.05, 1e-6);
  EXPECT_NEAR(r.min().y(), -0.08, 1e-6);
  d.at_m = 0.3;  // would stick out past the segment's start
  try {
    (void)make_door(Vec2(0, 0), Vec2(4, 0), 0.1, d, 0.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "at_m");
  }
}

TEST(Solids, PlantIsDeterministicClosedAndHasUndersides) {
  PlantParams p;
  p.position = Vec2(1, 1);
  p.leaves = 30;
  const PlantMeshes a = make_plant(p, 0.0), b = make_plant(p, 0.0);
  EXPECT_EQ(a.leaves.vertices, b.leaves.vertices);
  EXPECT_EQ(a.leaves.triangles.size(), 30u * 12u);
  for (const Mesh* m : {&a.pot, &a.stem, &a.leaves}) {
    EXPECT_TRUE(is_closed(*m));
    EXPECT_GT(signed_volume(*m), 0.0);
  }
  int down = 0, up = 0;
  for (const auto& t : a.leaves.triangles) {
    const Vec3 n = (a.leaves.vertices[t[1]] - a.leaves.vertices[t[0]])
                       .cross(a.leaves.vertices[t[2]] - a.leaves.vertices[t[0]])
                       .cast<double>()
                       .normalized();
    down += n.z()<-0.5, up += n.z()> 0.5;
  }
  EXPECT_GT(down, 30);  // each leaf's lower face
  EXPECT_GT(up, 30);
  EXPECT_LE(bounds(a.stem).max().z(), p.height_m + 1e-6);
  p.seed = 2;
  EXPECT_NE(make_plant(p, 0.0).leaves.vertices, a.leaves.vertices);
  p.leaves = 0;
  EXPECT_THROW((void)make_plant(p, 0.0), InputError);
}

TEST(Solids, ClosednessCheckCatchesHolesAndFlips) {
  Mesh box = make_box(Vec3(1, 1, 1), Pose::Identity());
  Mesh open = box;
  open.triangles.pop_back();
  EXPECT_FALSE(is_closed(open));
  Mesh flipped = box;
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_FALSE(is_closed(flipped));
  Mesh inside_out = box;
  for (auto& t : inside_out.triangles) std::swap(t[1], t[2]);
  EXPECT_TRUE(is_closed(inside_out));
  EXPECT_LT(signed_volume(inside_out), 0.0);
}

}  // namespace
}  // namespace evg::sim
