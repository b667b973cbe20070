#pragma once
// A planner's measure (docs/metrics.md, "Traversable floor"): where a robot of a stated height
// and radius could stand, by the truth and by the map, and where the map would send it into
// an obstacle. Plan-view, one verdict per grid column.
#include <cstdint>
#include <optional>
#include <vector>

#include "evg/core/grid.hpp"

namespace evg::metrics {

/// The robot: an upright cylinder, its disc footprint centred on a grid column's centre.
struct RobotParams {
  double height_m = 0.8;      ///< top of the robot above floor_z [m]
  double radius_m = 0.25;     ///< footprint radius [m]
  double clearance_m = 0.02;  ///< bottom of the robot above floor_z [m] (the floor is no obstacle)
  /// Throws InputError naming --robot-height / --robot-radius when a value is not finite, the
  /// radius is negative or the height not above the clearance.
  void validate_values() const;
  /// validate_values(), and also when the footprint is not smaller than the grid, the column
  /// [floor_z + clearance, floor_z + height] leaves the grid or holds no layer centre.
  void validate(const GridSpec& spec, double floor_z) const;
};

/// Default robot height: the rig's height above the floor plus this [m].
inline constexpr double kRobotHeightAboveRigM = 0.3;

/// What a column is for the robot, most severe first (the picture's order).
enum class TraversableVerdict : std::uint8_t {
  kFalseTraversable,  ///< the map calls the footprint free, the truth holds an obstacle in it
  kMissed,            ///< truly traversable, the map does not call it so
  kCalled,            ///< truly traversable and called so
  kNotTraversable,    ///< truly blocked and not called free
  kUnseen,            ///< no observed cell in the column: not scored (unless false traversable)
};
inline constexpr int kTraversableVerdictCount = 5;

/// Columns of each verdict and what they add up to; areas are counts times the cell area.
struct TraversableScore {
  RobotParams robot;
  int first_layer = 0, last_layer = 0;  ///< z layers of the robot's column (inclusive)
  double cell_area_m2 = 0.0;
  std::uint64_t seen = 0;                ///< columns with an observed cell in the robot's span
  std::uint64_t truly_traversable = 0;   ///< seen, footprint column truly free
  std::uint64_t called_traversable = 0;  ///< footprint column called empty (seen or not)
  std::uint64_t traversable_called = 0;  ///< truly traversable and called so
  std::uint64_t traversable_missed = 0;  ///< truly traversable, not called so
  std::uint64_t false_traversable = 0;   ///< called so, an obstacle truly in the footprint column
  std::vector<TraversableVerdict> plan;  ///< nx * ny, index i + nx j

  [[nodiscard]] double area_m2(std::uint64_t columns) const {
    return double(columns) * cell_area_m2;
  }
  /// traversable_called / truly_traversable; nullopt when nothing is truly traversable.
  [[nodiscard]] std::optional<double> recall() const;
};

/// The z layers of the robot's column: those whose centre lies at a height h above floor_z with
/// clearance <= h < height (the height bands' rule). {first, last}, inclusive; first > last
/// when there is none.
[[nodiscard]] std::pair<int, int> robot_layers(const GridSpec& spec, double floor_z,
                                               const RobotParams& robot);

/// Scores classes (from classify()) against a truth grid of TruthFlags for the robot. A cell
/// is called free only when its class is kEmpty (log-odds below the empty threshold): unknown
/// cells, observed or not, are not free. Footprint cells outside the grid are neither truly
/// nor called free. Throws ShapeError (shapes differ) or InputError (robot.validate()).
[[nodiscard]] TraversableScore score_traversable(const DenseGrid<std::uint8_t>& classes,
                                                 const DenseGrid<std::uint8_t>& truth,
                                                 double floor_z, const RobotParams& robot);

}  // namespace evg::metrics
