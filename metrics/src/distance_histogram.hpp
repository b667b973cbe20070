#pragma once
// Integer squared distances [cells^2], histogrammed so that sums are exact and the result does
// not depend on how cells were split across threads.
#include <cstdint>
#include <vector>

#include "evg/metrics/grid_score.hpp"

namespace evg::metrics::detail {

class SquaredDistanceHistogram {
 public:
  /// sq: an exact integer in float, or kNoFeature.
  void add(float sq);
  void merge(SquaredDistanceHistogram&& other);
  /// Distances in metres; nullopt stats when empty or when any distance was unreachable.
  [[nodiscard]] DistanceStats stats(double cell_size_m);

 private:
  static constexpr std::uint32_t kDenseBins = 1u << 16;  // up to 256 cells away
  std::vector<std::uint64_t> dense_;                     // allocated on first use
  std::vector<std::uint32_t> overflow_;                  // the rare far ones, unsorted
  std::uint64_t count_ = 0;
  std::uint64_t unreachable_ = 0;
};

}  // namespace evg::metrics::detail
