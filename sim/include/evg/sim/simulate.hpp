#pragma once
// A whole simulation run: a scene in, a data set with its exact truth and pictures out
// (layout: docs/dataset.md; the run itself: docs/simulate.md).
#include <cstddef>
#include <cstdint>
#include <string>

#include "evg/core/progress.hpp"
#include "evg/io/dataset.hpp"
#include "evg/sim/scene.hpp"

namespace evg::sim {

struct SimulateOptions {
  std::uint64_t seed = 1;     ///< every random draw of the run derives from it
  io::PoseNoise pose_noise;   ///< reported poses' jitter and drift (none by default)
  bool imperfections = true;  ///< false: ideal cameras and an exact reported calibration
  bool pictures = true;       ///< contact sheets under pictures/
  int threads = 0;            ///< worker threads; 0: all cores
  void validate() const;      ///< throws evg::InputError (file "simulate", key = the field)
};

struct SimulateResult {
  std::string out_dir;
  std::size_t views = 0;               ///< ground and overhead views
  std::size_t images = 0;              ///< textured and plain camera images written
  double calibration_residual_px = 0;  ///< measured max residual of the reported calibration
  std::size_t occupied_cells = 0;      ///< truth cells with kTruthOccupied
  std::size_t observed_cells = 0;      ///< truth cells with kTruthObserved
};

/// Renders every view of `scene` (already made quick if wanted) and writes the data set to
/// `out_dir`. Everything is built under `out_dir.partial-<pid>-<random>` (io::StagingDir) and
/// published at the end (by the open io::OutputTransaction, if any),
/// replacing an older `out_dir` only on success. Deterministic for a given scene and seed.
/// Throws evg::InputError for bad options or scene values, evg::IoError when writing fails.
[[nodiscard]] SimulateResult simulate(const Scene& scene, const SimulateOptions& options,
                                      const std::string& out_dir, const ProgressFn& progress = {});

}  // namespace evg::sim
