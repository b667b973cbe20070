#pragma once
// The plain cone rasteriser that tests hold rasterise_cone() to; private to evg::evidence.
#include "evg/evidence/evidence.hpp"

namespace evg::mapper {

/// Same cells and values (within the backbone table's linear interpolation error, below 1%
/// of the peak), from plain loops over the cone's bounding box and the analytic backbone.
void rasterise_cone_reference(const EvidenceRay& ray, const SensorModel& model,
                              const GridSpec& spec, std::vector<CellEvidence>& out);

}  // namespace evg::mapper
