// A model's hull: its own vertices, at most max_points of them, the bounding box kept.
#include <gtest/gtest.h>

#include <cmath>

#include "evg/core/error.hpp"
#include "evg/physics/settle.hpp"

namespace evg::physics {
namespace {

/// n points on an ellipsoid of semi-axes (a, b, c), spread by a spiral, plus its centre.
std::vector<Eigen::Vector3f> ellipsoid(int n, double a, double b, double c) {
  std::vector<Eigen::Vector3f> v;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1 - z * z), t = 2.39996 * i;
    v.emplace_back(float(a * r * std::cos(t)), float(b * r * std::sin(t)), float(c * z));
  }
  v.emplace_back(0.f, 0.f, 0.f);  // inside: never a hull vertex
  return v;
}

Vec3 lo_of(const std::vector<Vec3>& p) {
  Vec3 lo = p[0];
  for (const Vec3& q : p) lo = lo.cwiseMin(q);
  return lo;
}
Vec3 hi_of(const std::vector<Vec3>& p) {
  Vec3 hi = p[0];
  for (const Vec3& q : p) hi = hi.cwiseMax(q);
  return hi;
}

TEST(HullPart, ASmallHullKeepsAllItsVerticesAndDropsInteriorPoints) {
  const auto v = ellipsoid(30, 0.3, 0.2, 0.1);
  const ConvexPart part = hull_part(v, 64);
  EXPECT_EQ(part.kind, ConvexPart::Kind::kHull);
  EXPECT_EQ(part.points.size(), 30u);  // every spiral point is on the hull, the centre is not
  for (const Vec3& p : part.points) EXPECT_GT(p.norm(), 0.05);
}

TEST(HullPart, ALargeHullIsReducedToAtMostMaxPointsOfItsOwnVerticesKeepingTheBox) {
  const auto v = ellipsoid(2000, 0.3, 0.2, 0.1);
  const ConvexPart part = hull_part(v, 64);
  ASSERT_LE(part.points.size(), 64u);
  EXPECT_GE(part.points.size(), 60u);
  std::vector<Vec3> all;
  for (const auto& p : v) all.push_back(p.cast<double>());
  for (const Vec3& p : part.points) {  // each kept point is one of the model's vertices
    double nearest = 1e9;
    for (const Vec3& q : all) nearest = std::min(nearest, (p - q).norm());
    EXPECT_LT(nearest, 1e-9);
  }
  EXPECT_TRUE(lo_of(part.points).isApprox(lo_of(all), 1e-12));
  EXPECT_TRUE(hi_of(part.points).isApprox(hi_of(all), 1e-12));
  // Reduced, the hull still holds most of the ellipsoid's volume (4/3 pi abc).
  const double full = 4.0 / 3.0 * kPi * 0.3 * 0.2 * 0.1;
  EXPECT_GT(part_volume(part), 0.88 * full);
  EXPECT_LT(part_volume(part), full);
}

TEST(HullPart, VolumesOfTheThreeKindsAreExact) {
  ConvexPart box;
  box.half_extents = Vec3(0.1, 0.2, 0.3);
  EXPECT_NEAR(part_volume(box), 0.048, 1e-15);
  ConvexPart cylinder;
  cylinder.kind = ConvexPart::Kind::kCylinder;
  cylinder.radius_m = 0.5;
  cylinder.height_m = 2.0;
  EXPECT_NEAR(part_volume(cylinder), kPi * 0.5, 1e-12);
  ConvexPart tetra;
  tetra.kind = ConvexPart::Kind::kHull;
  tetra.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  EXPECT_NEAR(part_volume(tetra), 1.0 / 6.0, 1e-12);
}

TEST(HullPart, FlatOrTooFewOrNonFiniteVerticesAndTinyBudgetsAreRefused) {
  const std::vector<Eigen::Vector3f> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  EXPECT_THROW((void)hull_part(flat), InputError);
  EXPECT_THROW((void)hull_part({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), InputError);
  auto v = ellipsoid(30, 0.3, 0.2, 0.1);
  EXPECT_THROW((void)hull_part(v, 7), InputError);
  v[4].x() = std::nanf("");
  try {
    (void)hull_part(v);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "vertices[4]");
  }
}

}  // namespace
}  // namespace evg::physics
