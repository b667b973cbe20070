#pragma once
// Registration on the stereo hits (docs/registration.md, "Samples from the stereo hits"): each
// ray's best match as a point, and a map of how many hits lie near each cell. An evidence map
// holds a surface with a profile that depends on where it was seen from (the occupied blob
// along each ray, the near side carved free), so a one-stop map and a many-stop map disagree
// about where a surface is; the hits of any view scatter symmetrically about it.
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/match_curve.hpp"
#include "evg/evidence/sensor_model.hpp"
#include "evg/register/register.hpp"

namespace evg::mapper {

/// Each ray's best match, origin + best_range() * direction (world frame), for the rays the
/// sensor model would map (a best hypothesis, unique enough, between its minimum and maximum
/// range) whose match lies inside the grid. In the order of the views and their features.
[[nodiscard]] std::vector<Vec3> stereo_hits(const std::vector<ViewRanges>& views,
                                            const GridSpec& spec, const SensorModel& model);

/// A hit map: each hit adds 1 to its 8 nearest cell centres with trilinear weights, and each
/// cell holds log(1 + its sum), so that RegistrationTarget's probability rises with the hits
/// near a cell without saturating where hundreds lie. Deterministic (hits are added in order).
[[nodiscard]] DenseGrid<float> hit_map(const GridSpec& spec, const std::vector<Vec3>& hits);

/// A stop's hits as registration samples (prepare_point_samples), aiming at the stop's own hit
/// map with Residual::kMatchPartial and at 1 otherwise.
[[nodiscard]] PartialSamples prepare_hit_samples(const std::vector<Vec3>& hits,
                                                 const GridSpec& spec,
                                                 const RegisterParams& params);

}  // namespace evg::mapper
