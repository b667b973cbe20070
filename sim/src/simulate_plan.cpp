// The run plan: draws, layout paths and the records of dataset.json and truth/truth.json.
#include <filesystem>

#include "evg/core/error.hpp"
#include "evg/sim/pose_noise.hpp"
#include "evg/sim/robot_check.hpp"
#include "evg/sim/simulate_random.hpp"
#include "simulate_internal.hpp"

namespace evg::sim::simulate_detail {
namespace {

/// Fills the image paths of one view (relative to the data set root, docs/dataset.md).
void add_paths(const Rig& rig, const PlannedView& v, io::ViewRecord& record, io::TruthView& truth) {
  for (const RigCamera& cam : rig.cameras) {
    const std::string stem = v.id + "/" + cam.name;
    if (v.kind == io::ViewKind::kGround)
      record.textured.push_back("images/" + stem + "_textured.png");
    record.plain.push_back("images/" + stem + "_plain.png");
    truth.depth.push_back("truth/" + stem + "_depth.exr");
    truth.material.push_back("truth/" + stem + "_material.png");
    truth.instance.push_back("truth/" + stem + "_instance.png");
  }
}

std::vector<std::string> material_names(const World& world) {
  std::vector<std::string> names;
  for (const Material& m : world.materials) names.push_back(m.name);
  return names;
}

}  // namespace

RunPlan make_plan(const Scene& scene, const SimulateOptions& options) {
  options.validate();
  scene.grid.validate("grid");
  RunPlan plan;
  plan.scene = &scene;
  plan.options = options;
  ImperfectionParams imperfections = scene.imperfections;
  if (!options.imperfections) imperfections.disable_all();
  const Rig nominal = make_equilateral_rig(scene.rig);
  plan.cameras =
      draw_true_cameras(nominal, imperfections, derive_seed(options.seed, {kStreamCameras}));
  plan.calibration = report_calibration(plan.cameras.rig, imperfections.calibration_residual_px,
                                        derive_seed(options.seed, {kStreamCalibration}));
  plan.views = plan_views(scene.traverse, scene.floor_z, scene.overhead);
  if (scene.training_camera) {
    add_training_views(plan.views);
    plan.training.rig.cameras = {scene.training_camera->camera()};
    plan.training.response = {plan.cameras.response.at(0)};
  }
  check_robot_traverse(scene, plan.views);
  const std::vector<Pose> reported =
      reported_poses(plan.views, options.pose_noise, derive_seed(options.seed, {kStreamJitter}));

  io::Dataset& d = plan.dataset;
  d.name = scene.name;
  d.seed = options.seed;
  d.grid = scene.grid;
  d.floor_z = scene.floor_z;
  d.rig = plan.calibration.rig;
  d.training_rig = plan.training.rig;
  io::DatasetTruth& t = plan.truth;
  t.rig = plan.cameras.rig;
  t.training_rig = plan.training.rig;
  t.cameras = plan.cameras.response;
  t.calibration_residual_px = plan.calibration.max_residual_px;
  t.pose_noise = options.pose_noise;
  t.material_names = material_names(scene.world);
  t.instance_names = scene.world.objects;
  t.occupancy = "truth/occupancy.evg";
  t.albedo = "truth/albedo.evc";
  for (std::size_t i = 0; i < plan.views.size(); ++i) {
    const PlannedView& v = plan.views[i];
    io::ViewRecord record{v.id, v.kind, v.stop, v.heading_rad, reported[i], {}, {}};
    io::TruthView truth{v.id, v.T_world_rig, {}, {}, {}};
    add_paths(v.kind == io::ViewKind::kTraining ? d.training_rig : d.rig, v, record, truth);
    d.views.push_back(std::move(record));
    t.views.push_back(std::move(truth));
  }
  return plan;
}

void make_layout_directories(const std::string& root, const RunPlan& plan) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const PlannedView& v : plan.views) {
    fs::create_directories(root + "/images/" + v.id, ec);
    if (!ec) fs::create_directories(root + "/truth/" + v.id, ec);
    if (ec) throw IoError(root + "/images/" + v.id, "cannot create directory: " + ec.message());
  }
  fs::create_directories(root + "/truth", ec);
  if (plan.options.pictures) fs::create_directories(root + "/pictures", ec);
  if (ec) throw IoError(root, "cannot create directory: " + ec.message());
}

}  // namespace evg::sim::simulate_detail
