#include "evg/metrics/distance_transform.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <vector>

#include "distance_transform_reference.hpp"

namespace evg::metrics {
namespace {

/// Per-thread work space for one line of up to n cells.
struct LineScratch {
  std::vector<float> f, d;
  std::vector<int> v;     // parabola apexes of the lower envelope
  std::vector<double> z;  // boundaries between envelope parabolas
  explicit LineScratch(int n) : f(n), d(n), v(n), z(n + 1) {}
};

/// 1D transform d[q] = min_p (q - p)^2 + f[p] over the finite f[p] (FH, algorithm DT(f)).
/// Infinite samples are left out of the envelope, so a line with no finite sample stays
/// infinite and no inf - inf arithmetic happens.
void transform_line(int n, LineScratch& s) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (s.f[q] == kNoFeature) continue;
    const double fq = double(s.f[q]) + double(q) * q;
    double boundary = -1e300;
    while (k >= 0) {
      const int p = s.v[k];
      boundary = (fq - (double(s.f[p]) + double(p) * p)) / (2.0 * (q - p));
      if (boundary > s.z[k]) break;
      --k;
    }
    ++k;
    s.v[k] = q;
    s.z[k] = k == 0 ? -1e300 : boundary;
    s.z[k + 1] = 1e300;
  }
  if (k < 0) {
    std::fill(s.d.begin(), s.d.begin() + n, kNoFeature);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (s.z[j + 1] < q) ++j;
    const int p = s.v[j];
    s.d[q] = float(double(q - p) * (q - p) + s.f[p]);
  }
}

/// Transforms every line of `count` cells with the given element stride, starting at the
/// offsets first(line) for line in [0, lines).
template <class FirstOf>
void transform_lines(float* cells, std::size_t lines, int count, std::size_t stride,
                     FirstOf first_of) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines, 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      LineScratch s(count);
                      for (std::size_t line = r.begin(); line != r.end(); ++line) {
                        float* p = cells + first_of(line);
                        for (int q = 0; q < count; ++q) s.f[q] = p[q * stride];
                        transform_line(count, s);
                        for (int q = 0; q < count; ++q) p[q * stride] = s.d[q];
                      }
                    });
}

}  // namespace

DenseGrid<float> squared_distance_transform(const DenseGrid<std::uint8_t>& grid,
                                            FeatureTest is_feature) {
  const GridSpec& spec = grid.spec();
  const std::size_t nx = spec.dims.x(), ny = spec.dims.y(), nz = spec.dims.z();
  DenseGrid<float> out(spec);
  const std::uint8_t* in = grid.data();
  float* d = out.data();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, grid.size(), 1 << 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t n = r.begin(); n != r.end(); ++n)
                        d[n] = is_feature(in[n]) ? 0.0f : kNoFeature;
                    });
  // x lines are contiguous; y lines stride nx inside one z slab; z lines stride nx * ny.
  transform_lines(d, ny * nz, int(nx), 1, [&](std::size_t line) { return line * nx; });
  transform_lines(d, nx * nz, int(ny), nx,
                  [&](std::size_t line) { return (line / nx) * nx * ny + line % nx; });
  transform_lines(d, nx * ny, int(nz), nx * ny, [&](std::size_t line) { return line; });
  return out;
}

DenseGrid<float> squared_distance_transform_reference(const DenseGrid<std::uint8_t>& grid,
                                                      FeatureTest is_feature) {
  const GridSpec& spec = grid.spec();
  std::vector<CellIndex> features;
  for (std::size_t n = 0; n < grid.size(); ++n)
    if (is_feature(grid[n])) features.push_back(spec.cell_of_linear(n));
  DenseGrid<float> out(spec, kNoFeature);
  for (std::size_t n = 0; n < grid.size(); ++n) {
    const CellIndex c = spec.cell_of_linear(n);
    for (const CellIndex& f : features) out[n] = std::min(out[n], float((c - f).squaredNorm()));
  }
  return out;
}

}  // namespace evg::metrics
