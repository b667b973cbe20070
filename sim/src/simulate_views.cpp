// Rendering and writing one view: its camera images, truth images, observed cells and sheet.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "evg/io/image_io.hpp"
#include "evg/sim/contact_sheet.hpp"
#include "evg/sim/simulate_random.hpp"
#include "evg/sim/truth.hpp"
#include "simulate_internal.hpp"

namespace evg::sim::simulate_detail {
namespace {

constexpr int kSheetTileWidth = 320;  // view sheets show the images at half size (640 x 480)

double max_depth_m(const std::vector<RenderedImages>& images) {
  float m = 1.0f;
  for (const RenderedImages& r : images)
    for (float d : r.depth.data) m = std::max(m, d);
  return m;
}

std::string view_title(const PlannedView& v, std::uint64_t seed) {
  char buf[160];
  const double heading_deg = std::remainder(v.heading_rad * 180.0 / kPi, 360.0);
  if (v.kind == io::ViewKind::kOverhead)
    std::snprintf(buf, sizeof buf, "%s  OVERHEAD  HEADING %.0f DEG  SEED %llu", v.id.c_str(),
                  heading_deg, static_cast<unsigned long long>(seed));
  else if (v.kind == io::ViewKind::kTraining)
    std::snprintf(buf, sizeof buf, "%s  TRAINING CAMERA  STOP %d  HEADING %.0f DEG  SEED %llu",
                  v.id.c_str(), v.stop, heading_deg, static_cast<unsigned long long>(seed));
  else
    std::snprintf(buf, sizeof buf, "%s  STOP %d  HEADING %.0f DEG  SEED %llu", v.id.c_str(), v.stop,
                  heading_deg, static_cast<unsigned long long>(seed));
  return buf;
}

/// Rows: textured, plain, depth; columns: the cameras.
ImageU8 view_sheet(const RunPlan& plan, std::size_t v, const std::vector<RenderedImages>& images) {
  const Rig& rig = plan.cameras_of(v).rig;
  const int w = std::min(kSheetTileWidth, rig.cameras[0].model.width);
  const int h = w * rig.cameras[0].model.height / rig.cameras[0].model.width;
  const double far = max_depth_m(images);
  std::vector<ImageU8> tiles;
  std::vector<std::string> labels;
  const char* rows[3] = {"textured", "plain", "depth"};
  for (int row = 0; row < 3; ++row)
    for (std::size_t c = 0; c < rig.size(); ++c) {
      const RenderedImages& r = images[c];
      const ImageU8 image = row == 0   ? r.textured
                            : row == 1 ? r.plain
                                       : depth_picture(r.depth, far);
      tiles.push_back(fit_tile(image, w, h));
      labels.push_back(rig.cameras[c].name + " " + rows[row] + (image.empty() ? " (none)" : ""));
    }
  return tile_sheet(tiles, labels, int(rig.size()), view_title(plan.views[v], plan.options.seed));
}

}  // namespace

ImageU8 render_view(const Renderer& renderer, const RunPlan& plan, std::size_t v,
                    const std::string& root, DenseGrid<std::uint8_t>& observed,
                    const ImageDone& image_done) {
  const Scene& scene = *plan.scene;
  const PlannedView& view = plan.views[v];
  const io::ViewRecord& record = plan.dataset.views[v];
  const io::TruthView& truth = plan.truth.views[v];
  std::optional<Pose> T_world_projector;
  if (view.kind == io::ViewKind::kGround)
    T_world_projector = view.T_world_rig * scene.projector.T_rig_projector;
  std::vector<RenderedImages> images;
  const TrueCameras& cameras = plan.cameras_of(v);
  for (std::size_t c = 0; c < cameras.rig.size(); ++c) {
    const RigCamera& cam = cameras.rig.cameras[c];
    RenderCamera rc;
    rc.model = cam.model;
    rc.T_world_camera = view.T_world_rig * cam.T_rig_camera;
    rc.imperfections = cameras.response[c];
    rc.noise_seed = derive_seed(plan.options.seed, {kStreamSensorNoise, v, c});
    RenderedImages r = renderer.render(rc, T_world_projector, scene.projector);
    if (!record.textured.empty()) {
      io::write_png(root + "/" + record.textured[c], r.textured, io::PngContent::kCameraImage);
      image_done();
    }
    io::write_png(root + "/" + record.plain[c], r.plain, io::PngContent::kCameraImage);
    image_done();
    io::write_exr(root + "/" + truth.depth[c], r.depth);
    io::write_png(root + "/" + truth.material[c], r.material, io::PngContent::kLabels);
    io::write_png16(root + "/" + truth.instance[c], r.instance, io::PngContent::kLabels);
    ObservedParams marking;  // rays that hit nothing see across the whole grid
    marking.max_range_m = (scene.grid.max_corner() - scene.grid.origin).norm();
    (void)mark_observed(observed, cam.model, rc.T_world_camera, r.depth, marking);
    images.push_back(std::move(r));
  }
  if (plan.options.pictures)
    io::write_png(root + "/pictures/" + view.id + ".png", view_sheet(plan, v, images));
  return fit_tile(images[0].plain, kThumbWidth, kThumbHeight);
}

}  // namespace evg::sim::simulate_detail
