// evgrid export-training: a data set and its truth as training data: rectified pairs with
// Middlebury PFM (and KITTI PNG) disparity, REP 118 depth, ROS camera YAML, TUM poses
// (docs/training-data.md).
#include <cstdio>
#include <memory>
#include <sstream>

#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/io/dataset.hpp"
#include "evg/map/map_builder.hpp"
#include "evg/sim/render.hpp"
#include "evg/sim/scene.hpp"
#include "evg/training/training.hpp"
#include "terminal.hpp"

namespace evg::app {
namespace {

struct ExportTrainingArgs {
  std::string dataset_dir, out, formats = "middlebury", views, scene;
};

void run_export_training(const ExportTrainingArgs& a) {
  mapper::TrainingExportOptions options;
  options.middlebury = false;
  std::stringstream ss(a.formats);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "middlebury")
      options.middlebury = true;
    else if (item == "kitti")
      options.kitti = true;
    else
      throw InputError("", 0, "--format",
                       "unknown format '" + item + "' (middlebury, kitti, comma-separated)");
  }
  // Middlebury's PFM and calib.txt are the core of every pair; kitti adds the 16-bit PNG.
  options.middlebury = true;
  if (!a.views.empty()) {
    const io::Dataset ds = io::read_dataset(a.dataset_dir);
    options.views = mapper::parse_view_list(ds, a.views);
  }
  // --scene: the disparity of every rectified left camera is rendered, not resampled.
  std::unique_ptr<sim::Scene> scene;
  std::unique_ptr<sim::Renderer> renderer;
  if (!a.scene.empty()) {
    scene = std::make_unique<sim::Scene>(sim::load_scene(a.scene));
    renderer = std::make_unique<sim::Renderer>(scene->world);
    options.render_source = a.scene;
    options.render_depth = [&](const CameraModel& model, const Pose& T_world_camera) {
      return renderer->render_linear(model, T_world_camera, std::nullopt, scene->projector).depth;
    };
  }
  const mapper::TrainingExportResult r =
      mapper::export_training(a.dataset_dir, a.out, options, progress_printer());
  std::fprintf(stderr, "\n");
  std::printf(
      "wrote %s: %zu views x %zu pairs, %zu files; disparity for %.1f%% of rectified "
      "left pixels; %.2f s (%.3f s per view)\n",
      r.out_dir.c_str(), r.views, r.pairs, r.files,
      r.disparity_pixels ? 100.0 * double(r.disparity_valid) / double(r.disparity_pixels) : 0.0,
      r.seconds, r.seconds / double(r.views));
  if (r.rendered)
    std::printf("disparity rendered from %s (it reproduces the data set's truth depth to %.1e m)\n",
                a.scene.c_str(), r.render_check_max_m);
  else
    std::printf(
        "disparity resampled from the truth depth (depth edges and sub-pixel structures "
        "left out; --scene renders them)\n");
}

const RegisterCommand kExportTraining{
    {"export-training",
     "Export a data set's views and truth as stereo/depth training data (Middlebury, KITTI, ROS, "
     "TUM)",
     [](CLI::App& sub) {
       auto a = std::make_shared<ExportTrainingArgs>();
       sub.add_option("dataset", a->dataset_dir, "data set directory (with truth/)")->required();
       sub.add_option("--out", a->out, "output directory (outside the data set)")->required();
       sub.add_option("--format", a->formats,
                      "disparity formats, comma-separated: middlebury (always), kitti")
           ->default_val("middlebury");
       sub.add_option("--scene", a->scene,
                      "the data set's scene file: render each rectified disparity exactly "
                      "instead of resampling the truth depth");
       sub.add_option("--views", a->views,
                      "ground views: indices, ranges a-b or ids, comma-separated (default all)");
       sub.callback([a] { run_export_training(*a); });
     }}};

}  // namespace
}  // namespace evg::app
