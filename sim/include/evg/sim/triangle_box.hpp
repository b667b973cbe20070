#pragma once
// Exact triangle / grid-cell geometry in grid coordinates (one unit = one cell, the grid's min
// corner at 0, so cell (i, j, k) is the unit box [i, i+1] x [j, j+1] x [k, k+1]).
// The overlap test is Akenine-Moller's separating-axis test with a symbolic tie rule that
// makes cells half-open in the way the truth needs (docs/truth.md, "Surface rule").
#include <array>

#include "evg/core/grid.hpp"

namespace evg::sim {

/// A triangle in grid coordinates with what the overlap test needs precomputed.
struct GridTriangle {
  std::array<Vec3, 3> v;  ///< vertices [cells]
  Vec3 normal;            ///< (v1 - v0) x (v2 - v0): outward for counter-clockwise faces
  Vec3 centroid;          ///< [cells]

  /// Builds from grid-coordinate vertices; normal and centroid follow.
  static GridTriangle from_vertices(const Vec3& a, const Vec3& b, const Vec3& c);
  /// Zero area (its normal vanishes): it covers no surface and is skipped by the truth.
  [[nodiscard]] bool degenerate() const { return normal.squaredNorm() == 0.0; }
};

/// The truth's rule: does the triangle occupy cell `c`? True when the triangle, moved an
/// infinitesimal distance eps behind itself (against `normal`) and then shrunk by eps^2
/// toward its centroid, meets the closed unit box of the cell. Consequences: a triangle that
/// meets the cell's open interior occupies it; a face lying in a cell-face plane occupies only
/// the cell behind it; a contact along the triangle's own edge, sideways, does not count.
[[nodiscard]] bool triangle_occupies_cell(const GridTriangle& t, const CellIndex& c);

/// Plain closed-set Akenine-Moller test (touching counts), for comparison and tests.
/// `box_min`/`box_max` are in the triangle's coordinates.
[[nodiscard]] bool triangle_meets_closed_box(const GridTriangle& t, const Vec3& box_min,
                                             const Vec3& box_max);

/// A convex polygon from clipping a triangle by axis-aligned planes (at most 9 vertices).
struct ClipPolygon {
  std::array<Vec3, 9> p;
  int n = 0;

  /// Keeps the part with lo <= x[axis] <= hi (Sutherland-Hodgman).
  void clip(int axis, double lo, double hi);
  [[nodiscard]] double area() const;
  /// Range of the polygon along an axis; requires n > 0.
  void range(int axis, double& lo, double& hi) const;
};

[[nodiscard]] ClipPolygon polygon_of(const GridTriangle& t);

/// The part of the triangle inside the closed box [box_min, box_max].
[[nodiscard]] ClipPolygon clip_to_box(const GridTriangle& t, const Vec3& box_min,
                                      const Vec3& box_max);

}  // namespace evg::sim
