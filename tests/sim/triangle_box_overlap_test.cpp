// The triangle / box kernel: the closed Akenine-Moller test against brute-force sampling and
// clipping on random cases, and the truth's tie rule on the cases it exists for.
#include <gtest/gtest.h>

#include <random>

#include "evg/sim/triangle_box.hpp"

namespace evg::sim {
namespace {

GridTriangle tri(const Vec3& a, const Vec3& b, const Vec3& c) {
  return GridTriangle::from_vertices(a, b, c);
}

// Distance from p to the closed box.
double box_distance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
}

struct SampleSummary {
  bool strictly_inside = false;  ///< some sample in the open box
  double min_distance = 1e30;    ///< nearest sample to the closed box
};

SampleSummary sample(const GridTriangle& t, const Vec3& lo, const Vec3& hi, int n) {
  SampleSummary s;
  for (int a = 0; a <= n; ++a)
    for (int b = 0; a + b <= n; ++b) {
      const double u = double(a) / n, v = double(b) / n;
      const Vec3 p = t.v[0] + u * (t.v[1] - t.v[0]) + v * (t.v[2] - t.v[0]);
      s.strictly_inside |= (p.array() > lo.array()).all() && (p.array() < hi.array()).all();
      s.min_distance = std::min(s.min_distance, box_distance(p, lo, hi));
    }
  return s;
}

TEST(TriangleBox, ClosedTestAgreesWithSamplingAndClipping) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> coord(-1.5, 2.5), size(0.2, 1.5);
  int overlaps = 0;
  const int n = 60;
  for (int trial = 0; trial < 3000; ++trial) {
    const GridTriangle t =
        tri(Vec3(coord(rng), coord(rng), coord(rng)), Vec3(coord(rng), coord(rng), coord(rng)),
            Vec3(coord(rng), coord(rng), coord(rng)));
    const Vec3 lo(0.0, 0.0, 0.0), hi(size(rng), size(rng), size(rng));
    const bool overlap = triangle_meets_closed_box(t, lo, hi);
    const SampleSummary s = sample(t, lo, hi, n);
    // Sample spacing bounds how far a missed overlap can hide.
    const double spacing =
        std::max({(t.v[1] - t.v[0]).norm(), (t.v[2] - t.v[0]).norm(), (t.v[2] - t.v[1]).norm()}) /
        n;
    if (s.strictly_inside) {
      EXPECT_TRUE(overlap) << "trial " << trial;
    }
    if (overlap) {
      EXPECT_LE(s.min_distance, spacing) << "trial " << trial;
    }
    EXPECT_EQ(overlap, clip_to_box(t, lo, hi).n > 0) << "trial " << trial;
    overlaps += overlap;
  }
  EXPECT_GT(overlaps, 300);  // both outcomes exercised
  EXPECT_LT(overlaps, 2700);
}

TEST(TriangleBox, RuleAgreesWithInteriorSampling) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> coord(-1.0, 3.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const GridTriangle t =
        tri(Vec3(coord(rng), coord(rng), coord(rng)), Vec3(coord(rng), coord(rng), coord(rng)),
            Vec3(coord(rng), coord(rng), coord(rng)));
    const CellIndex c(1, 0, 1);
    const Vec3 lo = c.cast<double>(), hi = lo + Vec3::Ones();
    const bool occupies = triangle_occupies_cell(t, c);
    if (sample(t, lo, hi, 40).strictly_inside) {
      EXPECT_TRUE(occupies) << "trial " << trial;
    }
    if (!triangle_meets_closed_box(t, lo, hi)) {
      EXPECT_FALSE(occupies) << "trial " << trial;
    }
  }
}

TEST(TriangleBox, FaceOnACellBoundaryBelongsToTheCellBehindIt) {
  // In the plane x = 3, normal +x: behind it is x < 3, cell 2.
  const GridTriangle plus_x = tri(Vec3(3, 0.2, 0.2), Vec3(3, 0.8, 0.2), Vec3(3, 0.2, 0.8));
  ASSERT_GT(plus_x.normal.x(), 0);
  EXPECT_TRUE(triangle_occupies_cell(plus_x, CellIndex(2, 0, 0)));
  EXPECT_FALSE(triangle_occupies_cell(plus_x, CellIndex(3, 0, 0)));
  const GridTriangle minus_x = tri(Vec3(3, 0.2, 0.2), Vec3(3, 0.2, 0.8), Vec3(3, 0.8, 0.2));
  EXPECT_FALSE(triangle_occupies_cell(minus_x, CellIndex(2, 0, 0)));
  EXPECT_TRUE(triangle_occupies_cell(minus_x, CellIndex(3, 0, 0)));
  // Both closed cells touch it.
  EXPECT_TRUE(triangle_meets_closed_box(plus_x, Vec3(3, 0, 0), Vec3(4, 1, 1)));
}

TEST(TriangleBox, SidewaysContactAlongAnEdgeDoesNotCount) {
  // Horizontal triangle inside slab z in (2, 3) with edges on x = 1, y = 1 and a vertex at x = 3.
  const GridTriangle t = tri(Vec3(1, 1, 2.5), Vec3(3, 1, 2.5), Vec3(1, 3, 2.5));
  EXPECT_TRUE(triangle_occupies_cell(t, CellIndex(1, 1, 2)));
  EXPECT_FALSE(triangle_occupies_cell(t, CellIndex(0, 1, 2)));  // edge x = 1
  EXPECT_FALSE(triangle_occupies_cell(t, CellIndex(1, 0, 2)));  // edge y = 1
  EXPECT_FALSE(triangle_occupies_cell(t, CellIndex(3, 1, 2)));  // vertex at x = 3
  EXPECT_FALSE(triangle_occupies_cell(t, CellIndex(1, 1, 1)));  // not near z
}

TEST(TriangleBox, PlaneTouchingACornerCountsOnlyBehind) {
  // x + y + z = 3 through the corner (1, 1, 1) inside the triangle; normal (1, 1, 1).
  const GridTriangle t = tri(Vec3(3, 0, 0), Vec3(0, 3, 0), Vec3(0, 0, 3));
  ASSERT_GT(t.normal.x(), 0);
  EXPECT_TRUE(triangle_occupies_cell(t, CellIndex(0, 0, 0)));   // behind, touching at (1,1,1)
  EXPECT_FALSE(triangle_occupies_cell(t, CellIndex(1, 1, 1)));  // in front, touching there
  EXPECT_TRUE(triangle_occupies_cell(t, CellIndex(1, 1, 0)));   // cut through its interior
}

TEST(TriangleBox, ClippedAreaOfASquare) {
  const GridTriangle t = tri(Vec3(-1, -1, 0.5), Vec3(3, -1, 0.5), Vec3(-1, 3, 0.5));
  const ClipPolygon inside = clip_to_box(t, Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_NEAR(inside.area(), 1.0, 1e-12);
  // The hypotenuse x + y = 2 cuts the cell [0,1] x [1,2] in half and touches [1,2]^2.
  EXPECT_NEAR(clip_to_box(t, Vec3(0, 1, 0), Vec3(1, 2, 1)).area(), 0.5, 1e-12);
  EXPECT_NEAR(clip_to_box(t, Vec3(1, 1, 0), Vec3(2, 2, 1)).area(), 0.0, 1e-12);
  EXPECT_EQ(clip_to_box(t, Vec3(0, 0, 1), Vec3(1, 1, 2)).n, 0);
}

TEST(TriangleBox, DegenerateTriangleIsFlagged) {
  EXPECT_TRUE(tri(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)).degenerate());
  EXPECT_FALSE(tri(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)).degenerate());
}

}  // namespace
}  // namespace evg::sim
