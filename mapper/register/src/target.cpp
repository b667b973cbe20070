// The working map's pyramid of occupancy probabilities and its trilinear interpolation.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "evg/register/register.hpp"

namespace evg::mapper {
namespace {

constexpr float kUnknown = 0.5f;  // probability outside the grid

DenseGrid<float> probability_level(const DenseGrid<float>& log_odds, float scale) {
  DenseGrid<float> out(log_odds.spec(), kUnknown);
  const std::size_t n = log_odds.size();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 16), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      out[i] = 1.0f / (1.0f + std::exp(-scale * log_odds[i]));
  });
  return out;
}

// Each coarse cell takes the largest probability of its (up to) 2 x 2 x 2 children.
DenseGrid<float> max_pool(const DenseGrid<float>& fine) {
  const GridSpec& f = fine.spec();
  GridSpec c = f;
  c.cell_size = f.cell_size * 2;
  for (int a = 0; a < 3; ++a) c.dims[a] = (f.dims[a] + 1) / 2;
  DenseGrid<float> out(c, kUnknown);
  tbb::parallel_for(0, c.dims.z(), [&](int k) {
    for (int j = 0; j < c.dims.y(); ++j)
      for (int i = 0; i < c.dims.x(); ++i) {
        float m = 0.0f;
        for (int dz = 0; dz < 2; ++dz)
          for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
              const CellIndex child(2 * i + dx, 2 * j + dy, 2 * k + dz);
              if (f.contains(child)) m = std::max(m, fine.at(child));
            }
        out.at({i, j, k}) = m;
      }
  });
  return out;
}

// 1-2-1 along one axis, the edge cell repeated.
void blur_axis(DenseGrid<float>& g, int axis) {
  const GridSpec& s = g.spec();
  const std::size_t stride =
      axis == 0 ? 1 : (axis == 1 ? std::size_t(s.dims.x()) : std::size_t(s.dims.x()) * s.dims.y());
  const int len = s.dims[axis];
  if (len < 2) return;
  const DenseGrid<float> src = g.clone();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, g.size(), 1 << 14), [&](const auto& r) {
    for (std::size_t n = r.begin(); n != r.end(); ++n) {
      const int c = int((n / stride) % std::size_t(len));
      const float lo = src[c > 0 ? n - stride : n], hi = src[c + 1 < len ? n + stride : n];
      g[n] = 0.25f * lo + 0.5f * src[n] + 0.25f * hi;
    }
  });
}

// The value always; the gradient's sums only when asked for (half the calls are cost-only).
template <bool kGradient>
double cubic_sum(const DenseGrid<float>& g, bool catmull_rom, const Vec3& p_working,
                 Vec3* gradient) {
  const GridSpec& s = g.spec();
  const Vec3 u = (p_working - s.origin) / s.cell_size - Vec3::Constant(0.5);
  const Vec3 base = u.array().floor();
  const Vec3 t = u - base;
  const CellIndex c0 = base.cast<int>() - CellIndex::Ones();  // first of the 4 nodes per axis
  // Per axis, the cubic's weights over the 4 nodes and their derivatives.
  double w[3][4], d[3][4];
  for (int a = 0; a < 3; ++a) {
    const double x = t[a], x2 = x * x, x3 = x2 * x, m = 1 - x;
    if (catmull_rom) {  // interpolating: the value at a centre is the cell's own
      w[a][0] = 0.5 * (-x3 + 2 * x2 - x);
      w[a][1] = 0.5 * (3 * x3 - 5 * x2 + 2);
      w[a][2] = 0.5 * (-3 * x3 + 4 * x2 + x);
      w[a][3] = 0.5 * (x3 - x2);
      d[a][0] = 0.5 * (-3 * x2 + 4 * x - 1);
      d[a][1] = 0.5 * (9 * x2 - 10 * x);
      d[a][2] = 0.5 * (-9 * x2 + 8 * x + 1);
      d[a][3] = 0.5 * (3 * x2 - 2 * x);
      continue;
    }
    w[a][0] = m * m * m / 6;  // uniform cubic B-spline
    w[a][1] = (3 * x3 - 6 * x2 + 4) / 6;
    w[a][2] = (-3 * x3 + 3 * x2 + 3 * x + 1) / 6;
    w[a][3] = x3 / 6;
    d[a][0] = -0.5 * m * m;
    d[a][1] = 1.5 * x2 - 2 * x;
    d[a][2] = -1.5 * x2 + x + 0.5;
    d[a][3] = 0.5 * x2;
  }
  const bool inside = c0.x() >= 0 && c0.y() >= 0 && c0.z() >= 0 && c0.x() + 3 < s.dims.x() &&
                      c0.y() + 3 < s.dims.y() && c0.z() + 3 < s.dims.z();
  const std::size_t sy = std::size_t(s.dims.x()), sz = sy * std::size_t(s.dims.y());
  double value = 0, gx = 0, gy = 0, gz = 0;
  for (int k = 0; k < 4; ++k) {
    double vy = 0, gxy = 0, gyy = 0;
    for (int j = 0; j < 4; ++j) {
      double row = 0, drow = 0;
      if (inside) {
        const float* r = g.data() + s.linear(c0) + std::size_t(k) * sz + std::size_t(j) * sy;
        row = w[0][0] * r[0] + w[0][1] * r[1] + w[0][2] * r[2] + w[0][3] * r[3];
        if constexpr (kGradient)
          drow = d[0][0] * r[0] + d[0][1] * r[1] + d[0][2] * r[2] + d[0][3] * r[3];
      } else {
        for (int i = 0; i < 4; ++i) {
          const CellIndex c = c0 + CellIndex(i, j, k);
          const double v = s.contains(c) ? g.at(c) : kUnknown;
          row += w[0][i] * v;
          if constexpr (kGradient) drow += d[0][i] * v;
        }
      }
      vy += w[1][j] * row;
      if constexpr (kGradient) {
        gxy += w[1][j] * drow;
        gyy += d[1][j] * row;
      }
    }
    value += w[2][k] * vy;
    if constexpr (kGradient) {
      gx += w[2][k] * gxy;
      gy += w[2][k] * gyy;
      gz += d[2][k] * vy;
    }
  }
  if constexpr (kGradient) *gradient = Vec3(gx, gy, gz) / s.cell_size;
  return value;
}

}  // namespace

float median_positive_log_odds(const DenseGrid<float>& grid) {
  std::vector<float> v;
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (grid[i] > 0.0f) v.push_back(grid[i]);
  if (v.empty()) return 0.0f;
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

RegistrationTarget::RegistrationTarget(const DenseGrid<float>& working,
                                       const RegisterParams& params) {
  params.validate();
  working.spec().validate("working grid");
  spec_ = working.spec();
  interpolation_ = params.interpolation;
  if (params.normalised_log_odds > 0) {
    const float median = median_positive_log_odds(working);
    if (median > 0) log_odds_scale_ = params.normalised_log_odds / median;
  }
  levels_.push_back(probability_level(working, float(log_odds_scale_)));
  for (int l = 1; l < params.levels; ++l) {
    DenseGrid<float> next = max_pool(levels_.back());
    if (params.blur_coarse)
      for (int a = 0; a < 3; ++a) blur_axis(next, a);
    levels_.push_back(std::move(next));
  }
}

double RegistrationTarget::probability(int l, const Vec3& p_working, Vec3* gradient) const {
  return interpolation_ == Interpolation::kTrilinear ? trilinear(l, p_working, gradient)
                                                     : cubic(l, p_working, gradient);
}

double RegistrationTarget::cubic(int l, const Vec3& p_working, Vec3* gradient) const {
  const DenseGrid<float>& g = levels_[std::size_t(l)];
  const bool catmull_rom = interpolation_ == Interpolation::kCatmullRom;
  return gradient ? cubic_sum<true>(g, catmull_rom, p_working, gradient)
                  : cubic_sum<false>(g, catmull_rom, p_working, nullptr);
}

double RegistrationTarget::trilinear(int l, const Vec3& p_working, Vec3* gradient) const {
  const DenseGrid<float>& g = levels_[std::size_t(l)];
  const GridSpec& s = g.spec();
  const Vec3 u = (p_working - s.origin) / s.cell_size - Vec3::Constant(0.5);
  const Vec3 base = u.array().floor();
  const Vec3 f = u - base;
  const CellIndex c0 = base.cast<int>();
  float v[2][2][2];
  const bool inside = c0.x() >= 0 && c0.y() >= 0 && c0.z() >= 0 && c0.x() + 1 < s.dims.x() &&
                      c0.y() + 1 < s.dims.y() && c0.z() + 1 < s.dims.z();
  if (inside) {
    const std::size_t n = s.linear(c0), sy = std::size_t(s.dims.x()),
                      sz = std::size_t(s.dims.x()) * s.dims.y();
    const float* d = g.data() + n;
    v[0][0][0] = d[0];
    v[0][0][1] = d[1];
    v[0][1][0] = d[sy];
    v[0][1][1] = d[sy + 1];
    v[1][0][0] = d[sz];
    v[1][0][1] = d[sz + 1];
    v[1][1][0] = d[sz + sy];
    v[1][1][1] = d[sz + sy + 1];
  } else {
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const CellIndex c = c0 + CellIndex(dx, dy, dz);
          v[dz][dy][dx] = s.contains(c) ? g.at(c) : kUnknown;
        }
  }
  const double fx = f.x(), fy = f.y(), fz = f.z();
  // Along x, then y, then z.
  const double v00 = v[0][0][0] + fx * (v[0][0][1] - v[0][0][0]);
  const double v01 = v[0][1][0] + fx * (v[0][1][1] - v[0][1][0]);
  const double v10 = v[1][0][0] + fx * (v[1][0][1] - v[1][0][0]);
  const double v11 = v[1][1][0] + fx * (v[1][1][1] - v[1][1][0]);
  const double v0 = v00 + fy * (v01 - v00), v1 = v10 + fy * (v11 - v10);
  if (gradient) {
    const double d00 = v[0][0][1] - v[0][0][0], d01 = v[0][1][1] - v[0][1][0];
    const double d10 = v[1][0][1] - v[1][0][0], d11 = v[1][1][1] - v[1][1][0];
    const double dx0 = d00 + fy * (d01 - d00), dx1 = d10 + fy * (d11 - d10);
    const double gx = dx0 + fz * (dx1 - dx0);
    const double gy = (v01 - v00) + fz * ((v11 - v10) - (v01 - v00));
    const double gz = v1 - v0;
    *gradient = Vec3(gx, gy, gz) / s.cell_size;
  }
  return v0 + fz * (v1 - v0);
}

}  // namespace evg::mapper
