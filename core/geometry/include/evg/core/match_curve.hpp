#pragma once
// What the stereo front end hands the evidence back end: per feature, its ray and its whole
// match curve over the range hypotheses.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "evg/core/pose.hpp"

namespace evg {

struct RangedFeature {
  int camera = 0;                 ///< interest camera (rig index)
  Vec2 pixel{0, 0};               ///< in the interest camera's rectified image [px]
  Vec3 origin_world{0, 0, 0};     ///< ray origin: the interest camera's centre [m]
  Vec3 direction_world{1, 0, 0};  ///< unit ray direction
  std::vector<float> ranges;      ///< hypotheses along the ray, increasing [m]
  std::vector<float> costs;       ///< match cost per hypothesis (lower is better) [grey levels^2]
  int best = -1;                  ///< index of the minimum cost, -1 if no valid hypothesis
  /// The best range refined between hypotheses: the vertex of the parabola through the costs
  /// at best - 1, best, best + 1 (in hypothesis index, i.e. about linear in disparity), within
  /// half a step; the hypothesis itself at the ends of the curve. 0 if there is no best.
  [[nodiscard]] float best_range() const;
  /// The best hypothesis itself, unrefined [m]; 0 if there is no best.
  [[nodiscard]] float best_hypothesis_range() const { return best >= 0 ? ranges[best] : 0.0f; }
};

/// Offset of the vertex of the parabola through (-1, cm), (0, c0), (+1, cp), within half a
/// step; 0 where cm or cp is not finite or the three do not curve upwards. In T's arithmetic:
/// float for a match curve (best_range), double for self-calibration's 2-D search.
template <typename T>
[[nodiscard]] T parabola_vertex(T cm, T c0, T cp) {
  if (!std::isfinite(cm) || !std::isfinite(cp)) return T(0);
  const T curvature = cm - 2 * c0 + cp;
  if (!(curvature > 0)) return T(0);
  return std::clamp(T(0.5) * (cm - cp) / curvature, T(-0.5), T(0.5));
}

/// The runner-up of a match curve: its lowest finite cost more than `exclusion` hypotheses
/// away from the best (how distinctive the best match is); +infinity if there is none or no best.
[[nodiscard]] double runner_up_cost(const RangedFeature& f, int exclusion);

/// All features of one view.
struct ViewRanges {
  std::string view_id;
  std::vector<RangedFeature> features;
};

}  // namespace evg
