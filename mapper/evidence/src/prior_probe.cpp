#include "evg/evidence/prior_probe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "evg/core/grid_walk.hpp"
#include "evg/evidence/probability.hpp"

namespace evg::mapper {
namespace {

// Boundaries between consecutive hypotheses: half-way, and half a step beyond each end.
std::vector<double> hypothesis_bounds(const std::vector<float>& r, double cell) {
  const std::size_t n = r.size();
  std::vector<double> b(n + 1);
  for (std::size_t k = 1; k < n; ++k) b[k] = 0.5 * (double(r[k - 1]) + r[k]);
  const double first = n > 1 ? 0.5 * (r[1] - r[0]) : 0.5 * cell;
  const double last = n > 1 ? 0.5 * (r[n - 1] - r[n - 2]) : 0.5 * cell;
  b[0] = std::max(0.0, r[0] - first);
  b[n] = r[n - 1] + last;
  return b;
}

}  // namespace

std::vector<float> probe_log_odds(const DenseGrid<float>& grid, const RangedFeature& f) {
  const std::size_t n = f.ranges.size();
  constexpr float kNone = -std::numeric_limits<float>::infinity();
  std::vector<float> L(n, kNone);
  if (n == 0) return std::vector<float>();
  const GridSpec& spec = grid.spec();
  const std::vector<double> b = hypothesis_bounds(f.ranges, spec.cell_size);
  const Vec3 d = f.direction_world.normalized();
  std::size_t k = 0;
  walk_segment(spec, f.origin_world + b[0] * d, f.origin_world + b[n] * d,
               [&](const CellIndex& c, double t_enter, double t_exit) {
                 const double te = b[0] + t_enter, tx = b[0] + t_exit;
                 while (k < n && b[k + 1] <= te) ++k;
                 const float value = grid.at(c);
                 for (std::size_t j = k; j < n && b[j] < tx; ++j) L[j] = std::max(L[j], value);
                 return k < n;
               });
  for (float& v : L)
    if (v == kNone) v = 0.0f;  // outside the grid: nothing known
  return L;
}

std::vector<double> probe_prior(const DenseGrid<float>& grid, const RangedFeature& f,
                                const SensorModel& model) {
  std::vector<double> prior = default_prior(f.ranges.size(), model);
  const std::vector<float> L = probe_log_odds(grid, f);
  double sum = 0;
  for (std::size_t k = 0; k < prior.size(); ++k) {
    prior[k] *= 1.0 / (1.0 + std::exp(-model.prior_probe_scale * double(L[k])));
    sum += prior[k];
  }
  if (sum > 0)
    for (double& p : prior) p /= sum;
  return prior;
}

}  // namespace evg::mapper
