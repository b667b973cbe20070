// evgrid export-training: the data set and its truth in the formats training loaders read.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/image_io.hpp"
#include "evg/io/trajectory_io.hpp"
#include "evg/training/training.hpp"
#include "formats.hpp"

namespace fs = std::filesystem;

namespace evg::mapper {
namespace {

/// true when `inner` equals `outer` or lies below it (both made absolute, links resolved).
bool within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

fs::path absolute_clean(const std::string& p) {
  std::string s = p;
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return fs::weakly_canonical(fs::absolute(s));
}

void make_dir(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw IoError(p.string(), "cannot create directory: " + ec.message());
}

void copy(const std::string& from, const fs::path& to) {
  std::error_code ec;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw IoError(from, "cannot copy to " + to.string() + ": " + ec.message());
}

Eigen::Matrix<double, 3, 4> projection(const CameraModel& m, double tx) {
  Eigen::Matrix<double, 3, 4> P;
  P << m.fx, 0, m.cx, tx, 0, m.fy, m.cy, 0, 0, 0, 1, 0;
  return P;
}

std::string readme(const io::Dataset& ds, const std::vector<PairRectification>& pairs,
                   std::size_t views, bool textured, bool kitti, bool instances,
                   const std::string& rendered) {
  std::ostringstream s;
  s.precision(6);
  s << "evgrid training export of data set \"" << ds.name << "\" (seed " << ds.seed << "), "
    << views << " ground views, " << ds.rig.size() << " cameras, " << pairs.size()
    << " rectified pairs.\nWritten by `evgrid export-training`; docs/training-data.md in the "
       "evgrid sources describes every file.\n\n"
       "UNITS: metres, radians, pixels. Pixel (0, 0) is the centre of the top-left pixel.\n"
       "CALIBRATION AND POSES are the TRUE ones (truth/truth.json of the data set), the ones the\n"
       "images were rendered with, not the reported (noisy) calibration of dataset.json.\n\n"
       "FRAMES: camera optical frame x right, y down, z forward (OpenCV). Rig (body) frame x\n"
       "forward, y left, z up. World z up. Poses are T_world_X: p_world = T * p_X.\n"
       "DEPTH is z-depth along the camera's optical axis, NOT distance along the ray.\n\n"
       "views/VIEW/CAMERA.png            raw image, 8-bit RGB, regular light (as rendered: "
       "distortion,\n"
       "                                 gamma, noise, blur)\n";
  if (textured)
    s << "views/VIEW/CAMERA_textured.png   raw image lit by the rig's texture projector\n";
  s << "views/VIEW/CAMERA_depth.exr      float32 z-depth [m], 0 = no value (nothing hit)\n"
       "views/VIEW/CAMERA_depth_mm.png   uint16 z-depth [mm] (ROS REP 118), 0 = no value\n"
       "views/VIEW/CAMERA_material.png   uint8 material id, 255 = nothing hit (names below)\n";
  if (instances)
    s << "views/VIEW/CAMERA_instance.png   uint16 instance id, 0 = nothing hit (names below)\n";
  s << "calibration/CAMERA.yaml          ROS camera_calibration_parsers YAML of the raw camera\n"
       "                                 (plumb_bob: [k1, k2, 0, 0, 0]; R = I; P = [K | 0])\n"
       "calibration/rig_cameras.txt      T_rig_camera per camera: name tx ty tz qx qy qz qw\n"
       "calibration/PAIR/left.yaml, right.yaml  ROS stereo YAML of the rectified pair (raw K, D;\n"
       "                                 R raw -> rectified; P, right P[0][3] = -f * B)\n"
       "poses/rig.txt                    TUM trajectory of T_world_rig (timestamp tx ty tz qx qy "
       "qz qw)\n"
       "poses/CAMERA.txt                 TUM trajectory of T_world_camera (camera optical frame)\n"
       "poses/PAIR.txt                   TUM trajectory of the pair's rectified left camera\n"
       "                                 TIMESTAMP = the view's index in the data set [s]; no real "
       "time\n\n"
       "stereo/PAIR/VIEW/                one Middlebury-style scene per pair and view:\n"
       "  im0.png, im1.png               rectified left / right, 8-bit RGB, regular light; black\n"
       "                                 where the raw image does not reach\n";
  if (textured) s << "  im0_textured.png, im1_textured.png  the same, projector-lit\n";
  s << "  disp0.pfm                      float32 PFM, left disparity d = f * B / Z [px], little-\n"
       "                                 endian (scale -1), rows bottom to top, +inf = no value\n";
  if (kitti)
    s << "  disp0_kitti.png                uint16 PNG, round(d * 256), 0 = no value (KITTI)\n";
  s << "  depth0.exr                     float32 z-depth in the rectified left frame [m], 0 = "
       "none\n"
       "  depth0_mm.png                  uint16 the same in mm (REP 118), 0 = no value\n"
       "  material0.png                  uint8 material id of the rectified left pixel, 255 = "
       "none\n";
  if (instances)
    s << "  instance0.png                  uint16 instance id of the rectified left pixel, 0 = "
         "none\n";
  s << "  calib.txt                      Middlebury: cam0, cam1, doffs = 0, baseline [mm], width,\n"
       "                                 height, ndisp, isint, vmin, vmax; Z = baseline * f / (d + "
       "doffs)\n\n"
       "DISPARITY SOURCE: ";
  if (!rendered.empty())
    s << "rendered for each rectified left camera from " << rendered
      << ": d = f * B / Z\n"
         "exactly (float32) wherever the ray hits something; no value only where it hits "
         "nothing.\n";
  else
    s << "resampled from the raw truth depth of the left camera (inverse depth\n"
         "interpolated). NO VALUE also marks depth edges: where the raw pixels around a\n"
         "rectified ray do not lie on one smooth surface the truth along that ray is not known\n"
         "from the depth images, so it is left out rather than blended. A structure thinner\n"
         "than a raw pixel that falls between raw pixel centres is missed (about 0.1% of the\n"
         "pixels of the quick hallway); `evgrid export-training --scene` renders it instead.\n";
  s << "Material and instance images are resampled (nearest raw pixel) in both cases.\n";
  if (instances)
    s << "SEGMENTATION: material ids (uint8, 255 = none) and instance ids (uint16, 0 = none): an\n"
         "instance is one object of the scene file (a wall with its segments, a plant with its\n"
         "pot, stem and leaves, a model file with all its meshes), ids and names listed below.\n";
  else
    s << "SEGMENTATION: material ids only. The data set was written with schema 1, which has no\n"
         "instance images; simulate it again to get them.\n";
  s << "\nPAIRS (left_right: baseline, rectified f, cx, cy):\n";
  for (const auto& p : pairs)
    s << "  " << p.name << ": B = " << p.baseline_m << " m, f = " << p.rectified.fx
      << " px, cx = " << p.rectified.cx << ", cy = " << p.rectified.cy << ", " << p.rectified.width
      << " x " << p.rectified.height << "\n";
  return s.str();
}

}  // namespace

void TrainingExportOptions::validate() const {
  if (!middlebury && !kitti)
    throw InputError("", 0, "--format", "name at least one of middlebury, kitti");
  if (!(edge_tolerance_px > 0)) throw InputError("", 0, "edge_tolerance_px", "must be positive");
}

TrainingExportResult export_training(const std::string& dataset_dir, const std::string& out_dir,
                                     const TrainingExportOptions& options,
                                     const ProgressFn& progress) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  const fs::path ds_path = absolute_clean(dataset_dir);
  const fs::path out_path = absolute_clean(out_dir);
  if (within(out_path, ds_path))
    throw InputError(
        out_dir, 0, "--out",
        "lies inside (or is) the data set " + dataset_dir + "; choose a folder outside it");
  if (within(ds_path, out_path))
    throw InputError(out_dir, 0, "--out",
                     "holds the data set " + dataset_dir + ", which replacing it would delete");
  const io::Dataset ds = io::read_dataset(dataset_dir);
  const io::DatasetTruth truth = io::read_truth(dataset_dir);
  if (truth.views.size() != ds.views.size() || truth.rig.size() != ds.rig.size())
    throw InputError(ds.path("truth/truth.json"), 0, "views",
                     "truth does not match dataset.json (views or cameras)");
  std::vector<std::size_t> views = options.views;
  if (views.empty()) {
    for (std::size_t i = 0; i < ds.views.size(); ++i)
      if (ds.views[i].kind == io::ViewKind::kGround) views.push_back(i);
  }
  for (std::size_t v : views) {
    if (v >= ds.views.size())
      throw InputError(dataset_dir, 0, "--views",
                       "view index " + std::to_string(v) + " out of range");
    if (ds.views[v].kind != io::ViewKind::kGround)
      throw InputError(dataset_dir, 0, "--views",
                       ds.views[v].id + " is an overhead view; export-training takes ground views");
  }
  if (views.empty()) throw InputError(dataset_dir, 0, "views", "no ground views to export");

  const Rig& rig = truth.rig;  // the calibration the images were rendered with
  const std::vector<PairRectification> pairs = rectify_pairs(rig);
  bool textured = true, instances = true;
  for (std::size_t v : views) {
    textured = textured && ds.views[v].textured.size() == rig.size();
    instances = instances && truth.views[v].instance.size() == rig.size();
  }

  // A renderer must be the data set's world: it has to reproduce the first view's truth depth.
  double render_check = 0.0;
  if (options.render_depth) {
    const std::size_t v0 = views.front();
    for (std::size_t c = 0; c < rig.size(); ++c) {
      const ImageF truth_depth = io::read_image_f32(ds.path(truth.views[v0].depth.at(c)));
      const ImageF mine = options.render_depth(rig.cameras[c].model,
                                               rig.T_world_camera(truth.views[v0].T_world_rig, c));
      std::size_t differ = 0;
      for (std::size_t i = 0; i < truth_depth.data.size() && i < mine.data.size(); ++i) {
        const double d = std::abs(double(truth_depth.data[i]) - double(mine.data[i]));
        render_check = std::max(render_check, d);
        differ += d > 1e-3;
      }
      if (mine.data.size() != truth_depth.data.size() || differ > truth_depth.data.size() / 1000)
        throw InputError(options.render_source, 0, "--scene",
                         "does not render the truth depth of " + ds.views[v0].id + " " +
                             rig.cameras[c].name + " (" + std::to_string(differ) +
                             " pixels differ by over 1 mm): not the world of " + dataset_dir);
    }
  }

  io::StagingDir staging(out_path.string());
  const fs::path root = staging.path();
  TrainingExportResult result;
  result.out_dir = out_path.string();
  result.views = views.size();
  result.pairs = pairs.size();
  result.rendered = bool(options.render_depth);
  result.render_check_max_m = render_check;

  // calibration
  make_dir(root / "calibration");
  std::string rig_txt =
      "# T_rig_camera (camera optical frame -> rig body frame): name tx ty tz qx qy qz qw\n";
  for (std::size_t c = 0; c < rig.size(); ++c) {
    const RigCamera& cam = rig.cameras[c];
    detail::write_ros_camera_yaml((root / "calibration" / (cam.name + ".yaml")).string(), cam.name,
                                  cam.model, Mat3::Identity(), projection(cam.model, 0.0));
    rig_txt += cam.name + " " + io::tum_line(0, cam.T_rig_camera).substr(9);
    result.files += 1;
  }
  detail::write_text((root / "calibration" / "rig_cameras.txt").string(), rig_txt);
  result.files += 1;
  for (const auto& p : pairs) {
    make_dir(root / "calibration" / p.name);
    detail::write_ros_camera_yaml((root / "calibration" / p.name / "left.yaml").string(),
                                  rig.cameras[p.left].name, rig.cameras[p.left].model,
                                  p.R_left_rect.transpose(), projection(p.rectified, 0.0));
    detail::write_ros_camera_yaml((root / "calibration" / p.name / "right.yaml").string(),
                                  rig.cameras[p.right].name, rig.cameras[p.right].model,
                                  p.R_right_rect.transpose(),
                                  projection(p.rectified, -p.rectified.fx * p.baseline_m));
    result.files += 2;
  }

  // poses
  make_dir(root / "poses");
  std::string rig_poses,
      header = "# timestamp tx ty tz qx qy qz qw (TUM); timestamp = view index\n";
  std::vector<std::string> cam_poses(rig.size(), header), pair_poses(pairs.size(), header);
  rig_poses = "# T_world_rig, true\n" + header;
  for (std::size_t v : views) {
    const Pose& T = truth.views[v].T_world_rig;
    rig_poses += io::tum_line(double(v), T);
    for (std::size_t c = 0; c < rig.size(); ++c)
      cam_poses[c] += io::tum_line(double(v), rig.T_world_camera(T, c));
    for (std::size_t p = 0; p < pairs.size(); ++p)
      pair_poses[p] += io::tum_line(double(v), T * pairs[p].T_rig_rect);
  }
  detail::write_text((root / "poses" / "rig.txt").string(), rig_poses);
  for (std::size_t c = 0; c < rig.size(); ++c)
    detail::write_text((root / "poses" / (rig.cameras[c].name + ".txt")).string(),
                       "# T_world_camera of " + rig.cameras[c].name + ", true\n" + cam_poses[c]);
  for (std::size_t p = 0; p < pairs.size(); ++p)
    detail::write_text(
        (root / "poses" / (pairs[p].name + ".txt")).string(),
        "# T_world of the rectified left camera of " + pairs[p].name + ", true\n" + pair_poses[p]);
  result.files += 1 + rig.size() + pairs.size();

  std::string material_names = "MATERIAL IDS (material images):\n";
  for (std::size_t m = 0; m < truth.material_names.size(); ++m)
    material_names += "  " + std::to_string(m) + " " + truth.material_names[m] + "\n";
  std::string instance_names;
  if (instances) {
    instance_names = "\nINSTANCE IDS (instance images; 0 = nothing hit):\n";
    for (std::size_t i = 0; i < truth.instance_names.size(); ++i)
      instance_names += "  " + std::to_string(i + 1) + " " + truth.instance_names[i] + "\n";
  }
  detail::write_text((root / "README").string(),
                     readme(ds, pairs, views.size(), textured, options.kitti, instances,
                            options.render_depth ? options.render_source : "") +
                         "\n" + material_names + instance_names);
  result.files += 1;

  for (std::size_t n = 0; n < views.size(); ++n) {
    const std::size_t v = views[n];
    const io::ViewRecord& view = ds.views[v];
    const io::TruthView& tv = truth.views[v];
    const fs::path vdir = root / "views" / view.id;
    make_dir(vdir);
    std::vector<RawCameraImages> raw(rig.size());
    for (std::size_t c = 0; c < rig.size(); ++c) {
      const std::string& name = rig.cameras[c].name;
      const CameraModel& m = rig.cameras[c].model;
      raw[c].plain =
          io::read_camera_image(ds.path(view.plain.at(c)), view.id, name, m.width, m.height);
      copy(ds.path(view.plain.at(c)), vdir / (name + ".png"));
      if (textured) {
        raw[c].textured =
            io::read_camera_image(ds.path(view.textured.at(c)), view.id, name, m.width, m.height);
        copy(ds.path(view.textured.at(c)), vdir / (name + "_textured.png"));
        result.files += 1;
      }
      raw[c].depth = io::read_image_f32(ds.path(tv.depth.at(c)));
      copy(ds.path(tv.depth.at(c)), vdir / (name + "_depth.exr"));
      io::write_png16((vdir / (name + "_depth_mm.png")).string(),
                      detail::depth_to_mm(raw[c].depth));
      raw[c].material = io::read_image_u8(ds.path(tv.material.at(c)));
      copy(ds.path(tv.material.at(c)), vdir / (name + "_material.png"));
      result.files += 4;
      if (instances) {
        raw[c].instance = io::read_image_u16(ds.path(tv.instance.at(c)));
        copy(ds.path(tv.instance.at(c)), vdir / (name + "_instance.png"));
        result.files += 1;
      }
    }
    for (const auto& p : pairs) {
      const fs::path pdir = root / "stereo" / p.name / view.id;
      make_dir(pdir);
      ImageF rendered;
      if (options.render_depth)
        rendered = options.render_depth(p.rectified, truth.views[v].T_world_rig * p.T_rig_rect);
      const RectifiedPair r =
          rectify_view(p, rig, raw[p.left], raw[p.right], options.edge_tolerance_px,
                       options.render_depth ? &rendered : nullptr);
      io::write_png((pdir / "im0.png").string(), r.left, io::PngContent::kCameraImage);
      io::write_png((pdir / "im1.png").string(), r.right, io::PngContent::kCameraImage);
      if (textured) {
        io::write_png((pdir / "im0_textured.png").string(), r.left_textured,
                      io::PngContent::kCameraImage);
        io::write_png((pdir / "im1_textured.png").string(), r.right_textured,
                      io::PngContent::kCameraImage);
        result.files += 2;
      }
      write_pfm((pdir / "disp0.pfm").string(), r.disparity);
      if (options.kitti) {
        io::write_png16((pdir / "disp0_kitti.png").string(),
                        detail::disparity_to_kitti(r.disparity));
        result.files += 1;
      }
      io::write_exr((pdir / "depth0.exr").string(), r.depth);
      io::write_png16((pdir / "depth0_mm.png").string(), detail::depth_to_mm(r.depth));
      io::write_png((pdir / "material0.png").string(), r.material, io::PngContent::kLabels);
      if (instances) {
        io::write_png16((pdir / "instance0.png").string(), r.instance, io::PngContent::kLabels);
        result.files += 1;
      }
      detail::write_middlebury_calib((pdir / "calib.txt").string(), p.rectified, p.baseline_m,
                                     r.disparity);
      result.files += 8;
      result.disparity_pixels += r.disparity.data.size();
      for (float d : r.disparity.data) result.disparity_valid += std::isfinite(d) ? 1 : 0;
    }
    if (progress) progress("export", n + 1, views.size());
  }
  staging.commit();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace evg::mapper
