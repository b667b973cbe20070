#pragma once
// Mapping from imprecise poses (docs/registration.md, "Maps from imprecise runs"): each stop's
// evidence is registered against the map of the stops before it and added where it fits.
#include <cstddef>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/match_curve.hpp"
#include "evg/core/progress.hpp"
#include "evg/core/rig.hpp"
#include "evg/evidence/sensor_model.hpp"
#include "evg/map/map_builder.hpp"
#include "evg/register/register.hpp"

namespace evg::mapper {

/// What registration did to one stop.
struct StopRegistration {
  int stop = 0;
  std::vector<std::string> view_ids;
  /// Maps the stop's reported world frame into the map's: corrected T_world_rig =
  /// correction * reported T_world_rig. The first stop's is the identity (it fixes the frame).
  Pose correction = Pose::Identity();
  Pose first_guess = Pose::Identity();  ///< the correction registration started from
  bool registered = false;              ///< false: the first stop, or too few samples
  bool converged = false;
  std::vector<std::string> weak;  ///< directions the stop's evidence did not fix
  int iterations = 0;
  std::size_t samples = 0;
  double seconds = 0;  ///< registration, samples and pyramid included [s]
};

struct RegisteredMap {
  DenseGrid<float> grid;                ///< every view, corrected, mapped as build_map_from_ranges
  std::vector<StopRegistration> stops;  ///< in the order the stops came
  std::vector<ViewRanges> corrected;    ///< the views' rays in the map's frame
  MapStats stats;                       ///< of the final map
};

/// Moves a view's rays by `T` (origins and directions).
[[nodiscard]] ViewRanges transformed(const ViewRanges& view, const Pose& T);

/// Maps `views` (ranged with the reported poses; consecutive views with the same `stop_of_view`
/// form one stop) stop by stop: the first stop is added as reported; each later stop's raw
/// evidence is registered (`params`) against the raw evidence of the stops before it, starting
/// from the previous stop's correction (the reported motion since then), and its rays are
/// moved by the correction found. The returned grid maps every corrected view with `options`,
/// exactly as build_map_from_ranges() would. Throws evg::InputError for mismatched inputs.
[[nodiscard]] RegisteredMap build_registered_map(
    const GridSpec& spec, const Rig& rig, const std::vector<ViewRanges>& views,
    const std::vector<int>& stop_of_view, const SensorModel& model, const MapOptions& options,
    const RegisterParams& params, const ProgressFn& progress = {});

}  // namespace evg::mapper
