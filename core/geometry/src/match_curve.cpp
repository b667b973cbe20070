#include "evg/core/match_curve.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace evg {

float RangedFeature::best_range() const {
  if (best < 0) return 0.0f;
  const int n = int(ranges.size());
  if (best == 0 || best == n - 1) return ranges[best];
  const float delta = parabola_vertex(costs[best - 1], costs[best], costs[best + 1]);
  if (delta == 0) return ranges[best];
  const float step = delta > 0 ? ranges[best + 1] - ranges[best] : ranges[best] - ranges[best - 1];
  return ranges[best] + delta * step;
}

double runner_up_cost(const RangedFeature& f, int exclusion) {
  double c2 = std::numeric_limits<double>::infinity();
  if (f.best < 0) return c2;
  for (int k = 0; k < int(f.costs.size()); ++k)
    if (std::abs(k - f.best) > exclusion && std::isfinite(f.costs[k]))
      c2 = std::min(c2, double(f.costs[k]));
  return c2;
}

}  // namespace evg
