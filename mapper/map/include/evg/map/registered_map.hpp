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
#include "evg/io/dataset.hpp"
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
  /// The correction of the stop-by-stop pass, before any leave-one-out sweep.
  Pose sequential_correction = Pose::Identity();
  bool registered = false;  ///< false: the first stop, or too few samples
  bool converged = false;
  std::vector<std::string> weak;  ///< directions the stop's evidence did not fix
  int iterations = 0;
  std::size_t samples = 0;
  double seconds = 0;  ///< registration, samples and pyramid included [s]
};

/// What the odometry says about the motion from one stop to the next: with it, each stop's
/// registration is a compromise between its evidence and the reported motion
/// (RegisterParams::registration_sigma_m, MotionPrior).
struct OdometryPrior {
  /// One standard deviation of the reported motion's error from one stop to the next, at the
  /// rig, world frame: x, y, z [m], roll, pitch, yaw [rad]. All zero: no prior (the weak
  /// RegisterParams::prior_weight alone).
  Vec6 sigma = Vec6::Zero();
  /// The reported rig position of each view, in the order of the views [m].
  std::vector<Vec3> rig_position;
};

/// The relative-motion sigma between consecutive stops of the stated noise model
/// (docs/simulate.md): drift adds its step in x, y and yaw, the per-stop error twice (once per
/// stop), the jitter twice averaged over a stop's `views_per_stop` views; no sigma below
/// `floor_m` / `floor_rad` (a stated zero means "as good as the floor", not "exact").
[[nodiscard]] Vec6 relative_stop_sigma(const io::PoseNoise& stated, std::size_t views_per_stop,
                                       double floor_m = 1e-3, double floor_rad = 1e-3);

/// What each stop's registration scores (docs/registration.md).
enum class SamplesFrom {
  kEvidence,  ///< the stop's raw evidence cells against the growing map's raw evidence
  kHits,      ///< the stop's stereo hits against the hit map of the stops before it
};

struct RegisteredMap {
  DenseGrid<float> grid;                ///< every view, corrected, mapped as build_map_from_ranges
  std::vector<StopRegistration> stops;  ///< in the order the stops came
  std::vector<ViewRanges> corrected;    ///< the views' rays in the map's frame
  MapStats stats;                       ///< of the final map
};

/// The correction that moves a rig at `to` as `correction` moves one at `from`: the same shift
/// and the same turn, about `to` instead of `from`. The stated drift model's error is a position
/// error and a heading error about the rig's own axis (docs/simulate.md), so this, not the
/// correction itself, is what the previous stop's correction says about the next stop.
[[nodiscard]] Pose same_error_at(const Pose& correction, const Vec3& from, const Vec3& to);

/// Moves a view's rays by `T` (origins and directions).
[[nodiscard]] ViewRanges transformed(const ViewRanges& view, const Pose& T);

/// Maps `views` (ranged with the reported poses; consecutive views with the same `stop_of_view`
/// form one stop) stop by stop: the first stop is added as reported; each later stop's raw
/// evidence is registered (`params`) against the raw evidence of the stops before it, starting
/// from the previous stop's correction (the reported motion since then), and its rays are
/// moved by the correction found. With an `odometry` prior (sigma not zero), each registration
/// starts instead from the previous stop's error carried to this stop's rig (same_error_at) and
/// is pulled toward it by the odometry's stated error (MotionPrior, centred on the stop's first
/// view's rig). With SamplesFrom::kHits, the stop's stereo hits are registered against the hit
/// map of the corrected stops before it instead (stereo_hits.hpp); with Residual::kPointToPlane,
/// against those stops' local planes (plane_target.hpp), from the first guess when an odometry
/// prior is stated and after the hit map otherwise. The returned grid maps every corrected view
/// with `options`, exactly as build_map_from_ranges() would.
///
/// `refine_sweeps` (kHits only) then runs refine_stops() on the stop-by-stop corrections.
/// Throws evg::InputError for mismatched inputs.
[[nodiscard]] RegisteredMap build_registered_map(
    const GridSpec& spec, const Rig& rig, const std::vector<ViewRanges>& views,
    const std::vector<int>& stop_of_view, const SensorModel& model, const MapOptions& options,
    const RegisterParams& params, const ProgressFn& progress = {},
    const OdometryPrior& odometry = {}, SamplesFrom samples_from = SamplesFrom::kEvidence,
    int refine_sweeps = 0);

/// The most sweeps refine_stops() takes.
inline constexpr int kMaxRefineSweeps = 100;

/// Leave-one-out sweeps (docs/registration.md, "Leave-one-out sweeps"): registers each stop but
/// the first (it fixes the frame) again, on its stereo hits, against the hits of all the other
/// stops moved by their `stops[].correction`, and replaces its correction; `sweeps` times over,
/// forward, then backward. Registered in order, a stop met only the stops before it; here it
/// meets those after it too. With an `odometry` prior a swept stop starts from, and is pulled
/// toward, the mean of what its two neighbours' corrections say of it (same_error_at; the
/// stated sigma / sqrt(2), one neighbour's at the ends). `params` as for build_registered_map.
/// Throws evg::InputError when the views' stops and `stops` disagree or `sweeps` is not 0 to
/// kMaxRefineSweeps.
void refine_stops(const GridSpec& spec, const std::vector<ViewRanges>& views,
                  const std::vector<int>& stop_of_view, const SensorModel& model,
                  const RegisterParams& params, int sweeps, std::vector<StopRegistration>& stops,
                  const ProgressFn& progress = {}, const OdometryPrior& odometry = {});

}  // namespace evg::mapper
