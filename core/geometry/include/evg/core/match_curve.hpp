#pragma once
// What the stereo front end hands the evidence back end: per feature, its ray and its whole
// match curve over the range hypotheses.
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

/// All features of one view.
struct ViewRanges {
  std::string view_id;
  std::vector<RangedFeature> features;
};

}  // namespace evg
