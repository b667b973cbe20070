// Interior of closed solids: the winding number along the vertical line through each column's
// cell centres, from signed crossings of the faces (entering from below +1, leaving -1).
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "evg/sim/truth.hpp"
#include "truth_detail.hpp"

namespace evg::sim::truth_detail {
namespace {

struct Crossing {
  std::uint32_t column;
  double z;     ///< [cells]
  int winding;  ///< +1 entering (face looks down), -1 leaving
  int mesh;
  std::uint32_t tri;

  bool operator<(const Crossing& o) const {  // a total order: the sort is deterministic
    return std::tie(column, z, winding, mesh, tri) <
           std::tie(o.column, o.z, o.winding, o.mesh, o.tri);
  }
};

// 2D edge function of a -> b at p; positive on the left.
double edge(const Vec3& a, const Vec3& b, double x, double y) {
  return (b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x());
}

// Top-left rule for a counter-clockwise (seen from +z) triangle: a point on a shared edge
// belongs to exactly one of the two triangles, so no column crosses a surface twice.
bool owns(const Vec3& a, const Vec3& b, double e) {
  if (e != 0.0) return e > 0.0;
  const double dy = b.y() - a.y(), dx = b.x() - a.x();
  return dy < 0.0 || (dy == 0.0 && dx < 0.0);
}

void crossings_of(const GridTriangle& t, int mesh, std::uint32_t tri, const GridSpec& spec,
                  std::vector<Crossing>& out) {
  const Vec3& n = t.normal;
  if (n.z() == 0.0) return;  // vertical: the columns graze it
  const Vec3& a = t.v[0];
  const Vec3& b = n.z() > 0 ? t.v[1] : t.v[2];  // counter-clockwise seen from +z
  const Vec3& c = n.z() > 0 ? t.v[2] : t.v[1];
  const double x_lo = std::min({a.x(), b.x(), c.x()}), x_hi = std::max({a.x(), b.x(), c.x()});
  const double y_lo = std::min({a.y(), b.y(), c.y()}), y_hi = std::max({a.y(), b.y(), c.y()});
  const int i0 = std::max(0, int(std::ceil(x_lo - 0.5)));
  const int i1 = std::min(spec.dims.x() - 1, int(std::floor(x_hi - 0.5)));
  const int j0 = std::max(0, int(std::ceil(y_lo - 0.5)));
  const int j1 = std::min(spec.dims.y() - 1, int(std::floor(y_hi - 0.5)));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const double x = i + 0.5, y = j + 0.5;
      if (!owns(a, b, edge(a, b, x, y)) || !owns(b, c, edge(b, c, x, y)) ||
          !owns(c, a, edge(c, a, x, y)))
        continue;
      const double z = a.z() - (n.x() * (x - a.x()) + n.y() * (y - a.y())) / n.z();
      out.push_back({std::uint32_t(i + spec.dims.x() * j), z, n.z() < 0 ? 1 : -1, mesh, tri});
    }
}

std::vector<Crossing> all_crossings(const PreparedWorld& prepared, const GridSpec& spec) {
  const std::size_t n = prepared.triangles.size(), block = 1024;
  std::vector<std::vector<Crossing>> parts((n + block - 1) / block);
  tbb::parallel_for(std::size_t(0), parts.size(), [&](std::size_t p) {
    for (std::size_t t = p * block; t < std::min(n, (p + 1) * block); ++t)
      if (prepared.filled[prepared.mesh_of[t]])
        crossings_of(prepared.triangles[t], prepared.mesh_of[t], std::uint32_t(t), spec, parts[p]);
  });
  std::vector<Crossing> all;
  for (auto& part : parts) all.insert(all.end(), part.begin(), part.end());
  tbb::parallel_sort(all.begin(), all.end());
  return all;
}

}  // namespace

Interior find_interior(const PreparedWorld& prepared, const GridSpec& spec) {
  const std::vector<Crossing> crossings = all_crossings(prepared, spec);
  const std::size_t columns = std::size_t(spec.dims.x()) * spec.dims.y();
  Interior out;
  out.first.assign(columns + 1, 0);
  std::size_t c = 0;
  for (std::size_t col = 0; col < columns; ++col) {
    out.first[col] = std::uint32_t(out.runs.size());
    int winding = 0;
    InteriorRun run;
    double z_open = 0.0;
    for (; c < crossings.size() && crossings[c].column == col; ++c) {
      const int before = winding;
      winding += crossings[c].winding;
      if (before <= 0 && winding > 0) {
        z_open = crossings[c].z;
        run.mesh = crossings[c].mesh;
      } else if (before > 0 && winding <= 0) {
        // Cells whose centre k + 0.5 lies in [z_open, z_close).
        run.k_begin = std::max(0, int(std::ceil(z_open - 0.5)));
        run.k_end = std::min(spec.dims.z(), int(std::ceil(crossings[c].z - 0.5)));
        if (run.k_begin < run.k_end) out.runs.push_back(run);
      }
    }
  }
  out.first[columns] = std::uint32_t(out.runs.size());
  return out;
}

int interior_mesh(const Interior& interior, std::size_t column, int k) {
  for (std::uint32_t r = interior.first[column]; r < interior.first[column + 1]; ++r)
    if (k >= interior.runs[r].k_begin && k < interior.runs[r].k_end) return interior.runs[r].mesh;
  return -1;
}

}  // namespace evg::sim::truth_detail
