#pragma once
// The plain matcher that tests and benchmarks hold match_features() to; private to evg::stereo.
#include "evg/stereo/matcher.hpp"

namespace evg::mapper {

/// The same curve for one point by straightforward loops in double precision.
[[nodiscard]] RangedFeature match_feature_reference(const MatchView& view, const MatchSetup& setup,
                                                    const InterestPoint& point);

}  // namespace evg::mapper
