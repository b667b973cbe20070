#include "evg/core/grid.hpp"

#include <cmath>

#include "evg/core/error.hpp"

namespace evg {

void GridSpec::validate(const std::string& where) const {
  for (int a = 0; a < 3; ++a)
    if (dims[a] <= 0 || dims[a] > 4096)
      throw InputError(where, 0, "dims",
                       "each dimension must be in 1..4096, got " + std::to_string(dims[a]));
  if (cell_count() > (std::size_t(1) << 31))
    throw InputError(where, 0, "dims", "more than 2^31 cells");
  if (!(cell_size > 0) || !std::isfinite(cell_size))
    throw InputError(where, 0, "cell_size", "must be positive and finite");
  if (!origin.allFinite()) throw InputError(where, 0, "origin", "must be finite");
}

CellIndex GridSpec::cell_of_linear(std::size_t n) const {
  const std::size_t nx = dims.x(), ny = dims.y();
  return CellIndex(int(n % nx), int((n / nx) % ny), int(n / (nx * ny)));
}

CellIndex GridSpec::cell_of(const Vec3& p) const {
  const Vec3 q = (p - origin) / cell_size;
  return CellIndex(int(std::floor(q.x())), int(std::floor(q.y())), int(std::floor(q.z())));
}

void Thresholds::validate() const {
  if (!(empty <= occupied))
    throw InputError("thresholds", 0, "empty",
                     "the empty threshold must not exceed the occupied one");
}

ColumnCluster largest_cluster(const DenseGrid<float>& grid, int i, int j, float above) {
  ColumnCluster best;
  const int nz = grid.spec().dims.z();
  for (int k = 0; k < nz;) {
    if (!(grid.at(CellIndex(i, j, k)) > above)) {
      ++k;
      continue;
    }
    const int bottom = k;
    while (k < nz && grid.at(CellIndex(i, j, k)) > above) ++k;
    if (k - bottom >= best.top - best.bottom + 1) best = {bottom, k - 1};  // ties: higher run
  }
  return best;
}

}  // namespace evg
