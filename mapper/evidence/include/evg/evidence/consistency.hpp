#pragma once
// Free-space consistency (docs/sensor-model.md, "Consistency pass"): a second pass over the
// rays checks each against the grid the first pass built from all of them, in the spirit of
// visibility-based depth-map fusion (Merrell et al., ICCV 2007). A ray whose range peak lies
// where the other views saw free space is an ambiguous match gone far: it is dropped. A ray
// that passes through a cell the views agree is occupied sees through it (a leaf, an edge,
// a wrong far match): its empty evidence stops there, so it cannot carve what lies behind.
#include "evg/core/grid.hpp"
#include "evg/evidence/evidence.hpp"
#include "evg/evidence/sensor_model.hpp"

namespace evg::mapper {

/// What the check made of a ray.
enum class RayConsistency { kKept, kTruncated, kUnconfirmed, kDropped };

/// Checks `ray` against the first-pass grid: clears it (kDropped) when the largest log-odds
/// at its most probable peak (the axis from range - sigma to range + sigma) is below
/// model.consistency_free_log_odds; takes all its empty evidence (kUnconfirmed) when that
/// log-odds is below model.consistency_confirm_log_odds; else sets ray.empty_end at the first
/// cell on its axis,
/// nearer than that peak's empty margin, above model.consistency_occupied_log_odds
/// (kTruncated).
RayConsistency check_consistency(const DenseGrid<float>& first_pass, const SensorModel& model,
                                 EvidenceRay& ray);

}  // namespace evg::mapper
