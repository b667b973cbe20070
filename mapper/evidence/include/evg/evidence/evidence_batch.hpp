#pragma once
// Adding a batch of evidence cones to a grid on all cores with the same result as adding them
// one by one: cones are rasterised in parallel, their cells sorted into parts of the grid
// (blocks of kBlockCells cells, dealt round robin to kParts parts), and each part adds its
// cells in ray order, so every cell sees the same sums in the same order.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/evidence/evidence.hpp"
#include "evg/evidence/sensor_model.hpp"

namespace evg::mapper {

/// Buffers kept from batch to batch (their capacity is the point: no page faults per batch).
class ConeBatchScratch {
 public:
  static constexpr std::size_t kRaysPerTask = 32;
  static constexpr int kParts = 16;
  static constexpr int kBlockShift = 12;  ///< parts are dealt blocks of 2^12 cells (16 KiB)

 private:
  friend std::size_t add_cones(DenseGrid<float>&, const EvidenceRay*, std::size_t,
                               const SensorModel&, ConeBatchScratch&, DenseGrid<std::uint8_t>*);
  std::vector<std::vector<CellEvidence>> cones_;  // per task: one cone's cells
  std::vector<std::vector<CellEvidence>> parts_;  // per task and part
};

/// Rasterises `count` rays and adds their cells to `grid` (clamped to the model's cell clamp),
/// as rays[0], rays[1], ... one after the other would; with `support`, sums their positive
/// additions there too (apply_evidence). Returns the number of cell additions.
std::size_t add_cones(DenseGrid<float>& grid, const EvidenceRay* rays, std::size_t count,
                      const SensorModel& model, ConeBatchScratch& scratch,
                      DenseGrid<std::uint8_t>* support = nullptr);

}  // namespace evg::mapper
