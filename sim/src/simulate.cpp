#include "evg/sim/simulate.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <mutex>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/io/image_io.hpp"
#include "evg/io/pose_noise_spec.hpp"
#include "evg/sim/contact_sheet.hpp"
#include "evg/sim/pose_noise.hpp"
#include "evg/sim/truth.hpp"
#include "simulate_internal.hpp"

namespace evg::sim {
using simulate_detail::RunPlan;

namespace {

/// Serialises progress reports from the render workers and the voxeliser.
class SerialProgress {
 public:
  explicit SerialProgress(ProgressFn fn) : fn_(std::move(fn)) {}
  void operator()(const std::string& stage, std::size_t done, std::size_t total) {
    if (!fn_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    fn_(stage, done, total);
  }
  /// One more of `total` images finished.
  void image_done(std::size_t total) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++images_;
    if (fn_) fn_("render", images_, total);
  }

 private:
  ProgressFn fn_;
  std::mutex mutex_;
  std::size_t images_ = 0;
};

std::size_t camera_images(const io::Dataset& d) {
  std::size_t n = 0;
  for (const auto& v : d.views) n += v.textured.size() + v.plain.size();
  return n;
}

/// ORs the rendered views' observed bits into the truth.
void merge_observed(DenseGrid<std::uint8_t>& flags, const DenseGrid<std::uint8_t>& observed) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, flags.size(), 1 << 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t n = r.begin(); n != r.end(); ++n)
                        flags[n] |= observed[n] & kTruthObserved;
                    });
}

/// Cells with `flag` set (an integer sum: the same whatever the split).
std::size_t count_flag(const DenseGrid<std::uint8_t>& flags, std::uint8_t flag) {
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, flags.size(), 1 << 16), std::size_t{0},
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t n) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) n += (flags[i] & flag) != 0;
        return n;
      },
      [](std::size_t a, std::size_t b) { return a + b; });
}

/// Renders every view in parallel while the truth is voxelised beside them.
TruthGrid render_and_voxelize(const RunPlan& plan, const std::string& root,
                              std::vector<ImageU8>& thumbnails, SerialProgress& progress) {
  const Scene& scene = *plan.scene;
  TruthGrid truth;
  DenseGrid<std::uint8_t> observed(scene.grid, 0);
  const std::size_t total_images = camera_images(plan.dataset);
  tbb::task_group voxelizing;
  voxelizing.run([&] {
    truth = voxelize(
        scene.world, scene.grid, TruthParams{},
        [&](const std::string& stage, std::size_t d, std::size_t t) { progress(stage, d, t); });
  });
  try {
    const Renderer renderer(scene.world);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, plan.views.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t v = r.begin(); v != r.end(); ++v)
                          thumbnails[v] = simulate_detail::render_view(
                              renderer, plan, v, root, observed,
                              [&] { progress.image_done(total_images); });
                      });
  } catch (...) {
    voxelizing.cancel();
    voxelizing.wait();
    throw;
  }
  voxelizing.wait();
  merge_observed(truth.flags, observed);
  return truth;
}

void write_run_sheet(const RunPlan& plan, const std::string& root,
                     const std::vector<ImageU8>& thumbnails) {
  std::vector<std::string> labels;
  for (const auto& v : plan.views) labels.push_back(v.id);
  const int headings = plan.scene->traverse.headings;
  const int columns = headings * std::max(1, 8 / headings);  // whole stops per row
  const std::string title = plan.scene->name + "  " + std::to_string(plan.views.size()) +
                            " VIEWS  SEED " + std::to_string(plan.options.seed) + "  (CAM0 PLAIN)";
  io::write_png(root + "/pictures/run.png", tile_sheet(thumbnails, labels, columns, title));
}

}  // namespace

void SimulateOptions::validate() const {
  validate_pose_noise(pose_noise, "simulate");
  if (threads < 0 || threads > 1024)
    throw InputError("simulate", 0, "threads",
                     "must be in 0..1024, got " + std::to_string(threads));
}

SimulateResult simulate(const Scene& scene, const SimulateOptions& options,
                        const std::string& out_dir, const ProgressFn& progress_fn) {
  const RunPlan plan = simulate_detail::make_plan(scene, options);  // all checks before writing
  io::StagingDir staging(out_dir);
  const std::string& root = staging.path();
  simulate_detail::make_layout_directories(root, plan);
  SerialProgress progress(progress_fn);
  std::vector<ImageU8> thumbnails(plan.views.size());
  SimulateResult result;
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    TruthGrid truth = render_and_voxelize(plan, root, thumbnails, progress);
    result.occupied_cells = count_flag(truth.flags, kTruthOccupied);
    result.observed_cells = count_flag(truth.flags, kTruthObserved);
    io::write_grid(root + "/" + plan.truth.occupancy, truth.flags);
    io::write_colours(root + "/" + plan.truth.albedo, truth.albedo);
  });
  io::write_truth(root, plan.truth);
  io::write_dataset(root, plan.dataset);
  if (options.pictures) write_run_sheet(plan, root, thumbnails);
  staging.commit();
  result.out_dir = out_dir;
  result.views = plan.views.size();
  result.images = camera_images(plan.dataset);
  result.calibration_residual_px = plan.calibration.max_residual_px;
  return result;
}

}  // namespace evg::sim
