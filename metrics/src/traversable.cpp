#include "evg/metrics/traversable.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "evg/core/error.hpp"
#include "spec_text.hpp"

namespace evg::metrics {
namespace {

// Heights within this of the grid's top or bottom face count as on it [m].
constexpr double kFaceTolerance = 1e-6;

std::string metres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f m", v);
  return text;
}

/// Per column (index i + nx j): is every cell of the robot's span free (by `free_cell`)?
template <class FreeCell>
std::vector<std::uint8_t> free_columns(const GridSpec& s, int first, int last, FreeCell free_cell) {
  const std::size_t layer = std::size_t(s.dims.x()) * s.dims.y();
  std::vector<std::uint8_t> free(layer, 1);
  for (int k = first; k <= last; ++k) {
    const std::size_t base = std::size_t(k) * layer;
    for (std::size_t c = 0; c < layer; ++c) free[c] &= std::uint8_t(free_cell(base + c));
  }
  return free;
}

/// The configuration-space test: a column passes when every column whose centre lies within
/// `radius_cells` of its centre is free (and inside the grid). Row spans and per-row prefix
/// sums of blocked columns make it O(columns x footprint rows).
std::vector<std::uint8_t> erode_by_disc(const std::vector<std::uint8_t>& free, int nx, int ny,
                                        double radius_cells) {
  std::vector<std::uint32_t> blocked_before(std::size_t(nx + 1) * ny);  // per row, prefix sums
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t p = std::size_t(nx + 1) * j + i;
      blocked_before[p + 1] =
          blocked_before[p] + (free[std::size_t(i) + std::size_t(nx) * j] ? 0 : 1);
    }
  const double r2 = radius_cells * radius_cells + 1e-9;
  const int reach = int(std::floor(std::sqrt(r2)));
  std::vector<int> half_width(std::size_t(reach) + 1);
  for (int d = 0; d <= reach; ++d) half_width[d] = int(std::floor(std::sqrt(r2 - double(d) * d)));
  std::vector<std::uint8_t> out(free.size(), 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      bool ok = true;
      for (int dj = -reach; ok && dj <= reach; ++dj) {
        const int row = j + dj, w = half_width[std::size_t(std::abs(dj))];
        if (row < 0 || row >= ny || i - w < 0 || i + w >= nx) {
          ok = false;
        } else {
          const std::size_t p = std::size_t(nx + 1) * row;
          ok = blocked_before[p + i + w + 1] == blocked_before[p + i - w];
        }
      }
      out[std::size_t(i) + std::size_t(nx) * j] = ok;
    }
  return out;
}

}  // namespace

void RobotParams::validate_values() const {
  if (!std::isfinite(radius_m) || radius_m < 0.0)
    throw InputError("--robot-radius", 0, std::to_string(radius_m), "must be zero or positive");
  if (!std::isfinite(clearance_m) || clearance_m < 0.0)
    throw InputError("--robot-clearance", 0, std::to_string(clearance_m),
                     "must be zero or positive");
  if (!std::isfinite(height_m) || !(height_m > clearance_m))
    throw InputError("--robot-height", 0, std::to_string(height_m),
                     "must be above the robot's clearance of " + metres(clearance_m));
}

void RobotParams::validate(const GridSpec& spec, double floor_z) const {
  validate_values();
  const double half_extent = 0.5 * spec.cell_size * std::min(spec.dims.x(), spec.dims.y());
  if (radius_m >= half_extent)
    throw InputError("--robot-radius", 0, std::to_string(radius_m),
                     "must be below half the grid's width (" + metres(half_extent) + ")");
  const double top = spec.origin.z() + spec.cell_size * spec.dims.z() - floor_z;
  if (height_m > top + kFaceTolerance)
    throw InputError("--robot-height", 0, std::to_string(height_m),
                     "reaches above the grid's top, " + metres(top) + " above the floor");
  if (floor_z + clearance_m < spec.origin.z() - kFaceTolerance)
    throw InputError("--robot-clearance", 0, std::to_string(clearance_m),
                     "the robot's bottom lies below the grid");
  const auto [first, last] = robot_layers(spec, floor_z, *this);
  if (first > last)
    throw InputError("--robot-height", 0, std::to_string(height_m),
                     "the robot's column holds no layer centre of the grid");
}

std::pair<int, int> robot_layers(const GridSpec& s, double floor_z, const RobotParams& robot) {
  int first = s.dims.z(), last = -1;
  for (int k = 0; k < s.dims.z(); ++k) {
    // By the layer's centre, as the height bands count cells.
    const double h = s.origin.z() + (k + 0.5) * s.cell_size - floor_z;
    if (h >= robot.clearance_m && h < robot.height_m) {
      first = std::min(first, k);
      last = k;
    }
  }
  return {first, last};
}

std::optional<double> TraversableScore::recall() const {
  if (truly_traversable == 0) return std::nullopt;
  return double(traversable_called) / double(truly_traversable);
}

TraversableScore score_traversable(const DenseGrid<std::uint8_t>& classes,
                                   const DenseGrid<std::uint8_t>& truth, double floor_z,
                                   const RobotParams& robot) {
  if (classes.spec() != truth.spec())
    throw ShapeError("traversable: the grid (" + detail::describe(classes.spec()) +
                     ") and the truth (" + detail::describe(truth.spec()) + ") differ in shape");
  const GridSpec& s = classes.spec();
  robot.validate(s, floor_z);
  TraversableScore score;
  score.robot = robot;
  std::tie(score.first_layer, score.last_layer) = robot_layers(s, floor_z, robot);
  score.cell_area_m2 = s.cell_size * s.cell_size;
  const int nx = s.dims.x(), ny = s.dims.y(), first = score.first_layer, last = score.last_layer;

  const auto truly_free =
      free_columns(s, first, last, [&](std::size_t n) { return !(truth[n] & kTruthOccupied); });
  const auto called_free = free_columns(
      s, first, last, [&](std::size_t n) { return classes[n] == std::uint8_t(CellClass::kEmpty); });
  // "Seen" is the complement of free_columns over "not observed".
  const auto unseen =
      free_columns(s, first, last, [&](std::size_t n) { return !(truth[n] & kTruthObserved); });
  const double radius_cells = robot.radius_m / s.cell_size;
  const auto truly_ok = erode_by_disc(truly_free, nx, ny, radius_cells);
  const auto called_ok = erode_by_disc(called_free, nx, ny, radius_cells);

  score.plan.assign(truly_ok.size(), TraversableVerdict::kUnseen);
  for (std::size_t c = 0; c < truly_ok.size(); ++c) {
    const bool seen = !unseen[c];
    TraversableVerdict& v = score.plan[c];
    score.seen += seen;
    score.called_traversable += called_ok[c];
    if (called_ok[c] && !truly_ok[c]) {
      v = TraversableVerdict::kFalseTraversable;  // a collision risk, seen or not
      ++score.false_traversable;
    } else if (!seen) {
      v = TraversableVerdict::kUnseen;
    } else if (truly_ok[c]) {
      ++score.truly_traversable;
      v = called_ok[c] ? TraversableVerdict::kCalled : TraversableVerdict::kMissed;
      ++(called_ok[c] ? score.traversable_called : score.traversable_missed);
    } else {
      v = TraversableVerdict::kNotTraversable;
    }
  }
  return score;
}

}  // namespace evg::metrics
