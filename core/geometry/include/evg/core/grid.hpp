#pragma once
// The dense 3D grid: an axis-aligned box of cubic cells, x fastest in memory.
// Cell (i, j, k) covers [origin + (i, j, k) * cell_size, origin + (i+1, j+1, k+1) * cell_size).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evg/core/pose.hpp"

namespace evg {

using CellIndex = Eigen::Vector3i;

struct GridSpec {
  CellIndex dims{512, 512, 128};  ///< cells along x, y, z
  double cell_size = 0.02;        ///< edge of a cell [m]
  Vec3 origin{0.0, 0.0, 0.0};     ///< world position of the grid's min corner [m]

  void validate(const std::string& where = "grid") const;
  std::size_t cell_count() const { return std::size_t(dims.x()) * dims.y() * dims.z(); }
  bool contains(const CellIndex& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < dims.x() && c.y() < dims.y() &&
           c.z() < dims.z();
  }
  std::size_t linear(const CellIndex& c) const {
    return std::size_t(c.x()) +
           std::size_t(dims.x()) * (std::size_t(c.y()) + std::size_t(dims.y()) * c.z());
  }
  CellIndex cell_of_linear(std::size_t n) const;
  /// Cell holding a world point (may be outside the grid: check contains()).
  CellIndex cell_of(const Vec3& p_world) const;
  Vec3 centre(const CellIndex& c) const {
    return origin + (c.cast<double>() + Vec3::Constant(0.5)) * cell_size;
  }
  Vec3 max_corner() const { return origin + dims.cast<double>() * cell_size; }
  bool operator==(const GridSpec& o) const {
    return dims == o.dims && cell_size == o.cell_size && origin == o.origin;
  }
  bool operator!=(const GridSpec& o) const { return !(*this == o); }
};

/// A dense grid of T. Copying 32 M cells by accident is a bug: copy is explicit (clone()).
template <class T>
class DenseGrid {
 public:
  DenseGrid() = default;
  explicit DenseGrid(const GridSpec& spec, T fill = T{})
      : spec_(spec), cells_(spec.cell_count(), fill) {}
  DenseGrid(const DenseGrid&) = delete;
  DenseGrid& operator=(const DenseGrid&) = delete;
  DenseGrid(DenseGrid&&) noexcept = default;
  DenseGrid& operator=(DenseGrid&&) noexcept = default;

  [[nodiscard]] DenseGrid clone() const {
    DenseGrid g;
    g.spec_ = spec_;
    g.cells_ = cells_;
    return g;
  }
  [[nodiscard]] const GridSpec& spec() const { return spec_; }
  [[nodiscard]] std::size_t size() const { return cells_.size(); }
  T& operator[](std::size_t n) { return cells_[n]; }
  const T& operator[](std::size_t n) const { return cells_[n]; }
  T& at(const CellIndex& c) { return cells_[spec_.linear(c)]; }
  const T& at(const CellIndex& c) const { return cells_[spec_.linear(c)]; }
  T* data() { return cells_.data(); }
  const T* data() const { return cells_.data(); }
  std::vector<T>& values() { return cells_; }
  const std::vector<T>& values() const { return cells_; }

 private:
  GridSpec spec_;
  std::vector<T> cells_;
};

/// Truth-grid cell flags (uint8 per cell).
enum TruthFlags : std::uint8_t {
  kTruthOccupied = 1u << 0,  ///< the cell overlaps a solid
  kTruthObserved = 1u << 1,  ///< some camera of the run saw into or through the cell
};

/// Three-way cell state from the Two Thresholds.
enum class CellClass : std::uint8_t { kEmpty = 0, kUnknown = 1, kOccupied = 2 };

/// The Two Thresholds' defaults, in log-odds (also the colour and view stages' opaque cut).
inline constexpr float kOccupiedAbove = 0.5f;
inline constexpr float kEmptyBelow = -0.5f;

struct Thresholds {
  float occupied = kOccupiedAbove;  ///< log-odds above this: occupied
  float empty = kEmptyBelow;        ///< log-odds below this: empty
  void validate() const;
  CellClass classify(float log_odds) const {
    return log_odds > occupied ? CellClass::kOccupied
                               : (log_odds < empty ? CellClass::kEmpty : CellClass::kUnknown);
  }
};

/// A run of cells [bottom, top] (inclusive) of one grid column; empty when top < bottom.
struct ColumnCluster {
  int bottom = 0;
  int top = -1;
  [[nodiscard]] bool empty() const { return top < bottom; }
};

/// The plan view's rule, for both `evgrid render --plan` and `evgrid export --plan`: the
/// largest run of consecutive cells with log-odds above `above` in column (i, j); ties go to
/// the higher run.
[[nodiscard]] ColumnCluster largest_cluster(const DenseGrid<float>& grid, int i, int j,
                                            float above);

}  // namespace evg
