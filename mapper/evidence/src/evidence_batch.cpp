#include "evg/evidence/evidence_batch.hpp"

#include <tbb/parallel_for.h>

namespace evg::mapper {

std::size_t add_cones(DenseGrid<float>& grid, const EvidenceRay* rays, std::size_t count,
                      const SensorModel& model, ConeBatchScratch& scratch,
                      DenseGrid<std::uint8_t>* support) {
  using S = ConeBatchScratch;
  const std::size_t tasks = (count + S::kRaysPerTask - 1) / S::kRaysPerTask;
  if (scratch.cones_.size() < tasks) scratch.cones_.resize(tasks);
  if (scratch.parts_.size() < tasks * S::kParts) scratch.parts_.resize(tasks * S::kParts);
  // Each task's rays in order, each ray's cells into the parts they fall in.
  tbb::parallel_for(std::size_t(0), tasks, [&](std::size_t t) {
    std::vector<CellEvidence>& cone = scratch.cones_[t];
    std::vector<CellEvidence>* parts = &scratch.parts_[t * S::kParts];
    for (int p = 0; p < S::kParts; ++p) parts[p].clear();
    const std::size_t end = std::min(count, (t + 1) * S::kRaysPerTask);
    for (std::size_t i = t * S::kRaysPerTask; i < end; ++i) {
      cone.clear();
      rasterise_cone(rays[i], model, grid.spec(), cone);
      for (const CellEvidence& e : cone) parts[(e.cell >> S::kBlockShift) % S::kParts].push_back(e);
    }
  });
  // Each part on its own: tasks in order, so each cell's additions come in ray order (and
  // each support cell is written by one part only).
  const float clamp = float(model.cell_clamp);
  tbb::parallel_for(0, S::kParts, [&](int p) {
    for (std::size_t t = 0; t < tasks; ++t)
      apply_evidence(grid, scratch.parts_[t * S::kParts + p], clamp, support);
  });
  std::size_t updates = 0;
  for (std::size_t k = 0; k < tasks * S::kParts; ++k) updates += scratch.parts_[k].size();
  return updates;
}

}  // namespace evg::mapper
