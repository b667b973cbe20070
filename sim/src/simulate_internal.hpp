#pragma once
// Pieces of a simulation run shared by simulate.cpp and simulate_views.cpp (not an interface).
#include <functional>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/io/dataset.hpp"
#include "evg/sim/calibration.hpp"
#include "evg/sim/render.hpp"
#include "evg/sim/simulate.hpp"
#include "evg/sim/traverse.hpp"

namespace evg::sim::simulate_detail {

/// Everything drawn before rendering: cameras, calibration, poses and the records to write.
struct RunPlan {
  const Scene* scene = nullptr;
  SimulateOptions options;
  TrueCameras cameras;  ///< what renders the images
  /// The training camera (none: empty rig): calibrated exactly, with cam0's colour response,
  /// noise and blur, so that its colours agree with the rig's reference camera.
  TrueCameras training;
  ReportedCalibration calibration;  ///< what the mapper is told
  std::vector<PlannedView> views;   ///< true poses
  io::Dataset dataset;              ///< reported poses and calibration, image paths
  io::DatasetTruth truth;           ///< true poses and calibration, truth image paths
  /// The cameras that render view v: the rig, or the training camera for a training view.
  const TrueCameras& cameras_of(std::size_t v) const {
    return views[v].kind == io::ViewKind::kTraining ? training : cameras;
  }
};

/// Validates the scene's run settings and draws every random quantity of the run.
[[nodiscard]] RunPlan make_plan(const Scene& scene, const SimulateOptions& options);

/// Creates the directories of the layout under `root`.
void make_layout_directories(const std::string& root, const RunPlan& plan);

/// Called once per camera image written (any thread, serialised by the caller).
using ImageDone = std::function<void()>;

/// Renders view `v`'s cameras, writes their images under `root`, marks what they saw in
/// `observed` (thread-safe) and writes the view's contact sheet when pictures are on.
/// Returns the view's thumbnail for the run's sheet.
[[nodiscard]] ImageU8 render_view(const Renderer& renderer, const RunPlan& plan, std::size_t v,
                                  const std::string& root, DenseGrid<std::uint8_t>& observed,
                                  const ImageDone& image_done);

/// Thumbnail size of the run's contact sheet [px].
inline constexpr int kThumbWidth = 160;
inline constexpr int kThumbHeight = 120;

}  // namespace evg::sim::simulate_detail
