#include "evg/core/match_curve.hpp"

#include <algorithm>
#include <cmath>

namespace evg {

float RangedFeature::best_range() const {
  if (best < 0) return 0.0f;
  const int n = int(ranges.size());
  if (best == 0 || best == n - 1) return ranges[best];
  const float cm = costs[best - 1], c0 = costs[best], cp = costs[best + 1];
  const float curvature = cm - 2 * c0 + cp;
  if (!std::isfinite(cm) || !std::isfinite(cp) || !(curvature > 0)) return ranges[best];
  const float delta = std::clamp(0.5f * (cm - cp) / curvature, -0.5f, 0.5f);
  const float step = delta > 0 ? ranges[best + 1] - ranges[best] : ranges[best] - ranges[best - 1];
  return ranges[best] + delta * step;
}

}  // namespace evg
