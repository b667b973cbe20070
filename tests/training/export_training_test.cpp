// The training export held to the truth: a quick hallway data set is simulated and exported; the
// disparity is compared with f * B / Z of a depth image rendered afresh for the rectified left
// camera (from the exported calib.txt and pose, not from the library), rows are checked aligned by
// projecting the truth into the raw right camera and rectifying it with OpenCV from the exported
// YAML, and every file is read back by OpenCV and yaml-cpp.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/image_io.hpp"
#include "evg/sim/render.hpp"
#include "evg/sim/scene.hpp"
#include "evg/sim/simulate.hpp"
#include "evg/test/temp_dir.hpp"
#include "evg/training/training.hpp"

namespace {
namespace fs = std::filesystem;

struct Calib {
  double f = 0, cx = 0, cy = 0, baseline_m = 0, doffs = -1;
  int width = 0, height = 0, ndisp = 0;
};

Calib read_calib(const std::string& path) {
  std::ifstream f(path);
  std::map<std::string, std::string> kv;
  std::string line;
  while (std::getline(f, line)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  Calib c;
  double zero = 0;
  char ch = 0;
  std::istringstream cam0(kv.at("cam0"));
  cam0 >> ch >> c.f >> zero >> c.cx >> ch >> zero >> zero >> c.cy;
  c.baseline_m = std::stod(kv.at("baseline")) / 1000.0;
  c.doffs = std::stod(kv.at("doffs"));
  c.width = std::stoi(kv.at("width"));
  c.height = std::stoi(kv.at("height"));
  c.ndisp = std::stoi(kv.at("ndisp"));
  EXPECT_EQ(kv.at("cam0"), kv.at("cam1")) << path;
  return c;
}

/// The ideal pinhole of a rectified image, from its calib.txt.
evg::CameraModel rectified_camera(const Calib& c) {
  evg::CameraModel m;
  m.width = c.width;
  m.height = c.height;
  m.fx = m.fy = c.f;
  m.cx = c.cx;
  m.cy = c.cy;
  m.k1 = m.k2 = 0;
  return m;
}

/// timestamp -> pose from a TUM file.
std::map<long, evg::Pose> read_tum(const std::string& path) {
  std::ifstream f(path);
  std::map<long, evg::Pose> poses;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double t, x, y, z, qx, qy, qz, qw;
    s >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
    EXPECT_TRUE(bool(s)) << path << ": " << line;
    EXPECT_NEAR(qx * qx + qy * qy + qz * qz + qw * qw, 1.0, 1e-6) << path;
    evg::Pose T = evg::Pose::Identity();
    T.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    T.translation() = evg::Vec3(x, y, z);
    poses[std::lround(t)] = T;
  }
  return poses;
}

cv::Mat yaml_matrix(const YAML::Node& node) {
  const int rows = node["rows"].as<int>(), cols = node["cols"].as<int>();
  const auto data = node["data"].as<std::vector<double>>();
  EXPECT_EQ(data.size(), std::size_t(rows * cols));
  cv::Mat m(rows, cols, CV_64F);
  for (int i = 0; i < rows * cols; ++i) m.at<double>(i / cols, i % cols) = data[i];
  return m;
}

long view_index(const std::string& id) { return std::stol(id.substr(1)); }

class ExportTraining : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 1);
    tmp_ = new evg::test::TempDir;
    scene_ = new evg::sim::Scene(evg::sim::load_scene(scene_path()));
    evg::sim::make_quick(*scene_);
    evg::sim::SimulateOptions sim;
    sim.pictures = false;
    (void)evg::sim::simulate(*scene_, sim, dataset());
    renderer_ = new evg::sim::Renderer(scene_->world);
    // the test's world must be the data set's: the raw cam0 depth of v000 re-renders exactly
    const evg::io::DatasetTruth truth = evg::io::read_truth(dataset());
    const evg::ImageF raw = evg::io::read_image_f32(dataset() + "/" + truth.views[0].depth[0]);
    const auto lin = renderer_->render_linear(
        truth.rig.cameras[0].model, truth.rig.T_world_camera(truth.views[0].T_world_rig, 0),
        std::nullopt, scene_->projector);
    for (std::size_t i = 0; i < raw.data.size(); ++i)
      ASSERT_NEAR(raw.data[i], lin.depth.data[i], 1e-4) << "the test's world is not the data set's";

    evg::mapper::TrainingExportOptions options;
    options.kitti = true;
    const evg::mapper::TrainingExportResult r =
        evg::mapper::export_training(dataset(), out(), options);
    std::printf(
        "exported %zu views x %zu pairs, %zu files, disparity at %.1f%% of pixels, "
        "%.3f s per view\n",
        r.views, r.pairs, r.files, 100.0 * double(r.disparity_valid) / double(r.disparity_pixels),
        r.seconds / double(r.views));
    options.render_source = scene_path();
    options.render_depth = [](const evg::CameraModel& m, const evg::Pose& T) {
      return renderer_->render_linear(m, T, std::nullopt, scene_->projector).depth;
    };
    const evg::mapper::TrainingExportResult q =
        evg::mapper::export_training(dataset(), out_rendered(), options);
    std::printf(
        "rendered export: disparity at %.1f%% of pixels, %.3f s per view, render check "
        "%.1e m\n",
        100.0 * double(q.disparity_valid) / double(q.disparity_pixels), q.seconds / double(q.views),
        q.render_check_max_m);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete scene_;
    delete tmp_;
  }
  static std::string scene_path() { return std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene"; }
  static std::string dataset() { return tmp_->file("ds"); }
  static std::string out() { return tmp_->file("training"); }
  static std::string out_rendered() { return tmp_->file("training_rendered"); }
  static std::vector<std::string> pair_names() {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(out() + "/stereo"))
      names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
  static std::vector<std::string> view_ids(const std::string& pair) {
    std::vector<std::string> ids;
    for (const auto& e : fs::directory_iterator(out() + "/stereo/" + pair))
      ids.push_back(e.path().filename());
    std::sort(ids.begin(), ids.end());
    return ids;
  }
  static evg::test::TempDir* tmp_;
  static evg::sim::Scene* scene_;
  static evg::sim::Renderer* renderer_;
};
evg::test::TempDir* ExportTraining::tmp_ = nullptr;
evg::sim::Scene* ExportTraining::scene_ = nullptr;
evg::sim::Renderer* ExportTraining::renderer_ = nullptr;

TEST_F(ExportTraining, WritesEveryPairOfEveryGroundViewAndNothingHalfWritten) {
  const evg::io::Dataset ds = evg::io::read_dataset(dataset());
  std::size_t ground = 0;
  for (const auto& v : ds.views) ground += v.kind == evg::io::ViewKind::kGround;
  ASSERT_GT(ground, 0u);
  EXPECT_EQ(pair_names(), (std::vector<std::string>{"cam0_cam1", "cam0_cam2", "cam2_cam1"}));
  for (const auto& p : pair_names()) {
    EXPECT_EQ(view_ids(p).size(), ground) << p;
    EXPECT_EQ(read_tum(out() + "/poses/" + p + ".txt").size(), ground);
    for (const char* f : {"im0.png", "im1.png", "im0_textured.png", "im1_textured.png", "disp0.pfm",
                          "disp0_kitti.png", "calib.txt", "depth0.exr", "depth0_mm.png",
                          "material0.png", "instance0.png"})
      EXPECT_TRUE(fs::exists(out() + "/stereo/" + p + "/" + view_ids(p).front() + "/" + f)) << f;
  }
  EXPECT_EQ(read_tum(out() + "/poses/rig.txt").size(), ground);
  for (const auto& e : fs::directory_iterator(tmp_->path()))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  std::ifstream readme(out() + "/README");
  std::stringstream text;
  text << readme.rdbuf();
  for (const char* s : {"z-depth", "+inf", "0 = no value", "INSTANCE IDS", "TUM", "T_world_rig"})
    EXPECT_NE(text.str().find(s), std::string::npos) << s;
}

struct DisparityCheck {
  std::size_t compared = 0, hits = 0, off = 0, value_on_miss = 0;
  double worst = 0, mean = 0, p50 = 0, p999 = 0;
};

// The truth, independently: render the rectified left camera (exported intrinsics and pose)
// with the scene's world and compare the exported disparity with f * B / Z at every pixel.
DisparityCheck check_disparity(const std::string& out_dir, const std::vector<std::string>& pairs,
                               const evg::sim::Renderer& renderer,
                               const evg::sim::ProjectorParams& projector) {
  DisparityCheck k;
  std::vector<double> errors;
  for (const auto& p : pairs) {
    const auto poses = read_tum(out_dir + "/poses/" + p + ".txt");
    for (const auto& e : fs::directory_iterator(out_dir + "/stereo/" + p)) {
      const std::string id = e.path().filename();
      const std::string dir = out_dir + "/stereo/" + p + "/" + id + "/";
      const Calib c = read_calib(dir + "calib.txt");
      EXPECT_EQ(c.doffs, 0.0);
      const evg::CameraModel m = rectified_camera(c);
      const auto lin = renderer.render_linear(m, poses.at(view_index(id)), std::nullopt, projector);
      const cv::Mat d = cv::imread(dir + "disp0.pfm", cv::IMREAD_UNCHANGED);
      EXPECT_EQ(d.type(), CV_32FC1) << dir;
      EXPECT_EQ(d.cols, c.width);
      if (d.type() != CV_32FC1 || d.cols != c.width) return k;
      for (int v = 0; v < d.rows; ++v) {
        for (int u = 0; u < d.cols; ++u) {
          const float disp = d.at<float>(v, u);
          const float Z = lin.depth.at(u, v);
          if (Z > 0) ++k.hits;
          if (!std::isfinite(disp)) {
            EXPECT_TRUE(std::isinf(disp) && disp > 0) << "no value must be +inf";
            continue;
          }
          EXPECT_LE(disp, float(c.ndisp));
          if (Z <= 0) {
            ++k.value_on_miss;
            continue;
          }
          const double err = std::abs(double(disp) - c.f * c.baseline_m / Z);
          errors.push_back(err);
          k.worst = std::max(k.worst, err);
          k.mean += err;
          k.off += err > 0.01;
        }
      }
    }
  }
  k.compared = errors.size();
  if (errors.empty()) return k;
  k.mean /= double(k.compared);
  std::sort(errors.begin(), errors.end());
  k.p50 = errors[errors.size() / 2];
  k.p999 = errors[std::size_t(0.999 * double(errors.size() - 1))];
  std::printf(
      "%s: disparity vs f*B/Z of the freshly rendered rectified camera: %zu pixels "
      "(%.1f%% of the rendered hits), median error %.1e px, mean %.1e, 99.9%% %.1e, max "
      "%.1e px; %zu (%.3f%%) over 0.01 px\n",
      fs::path(out_dir).filename().c_str(), k.compared, 100.0 * double(k.compared) / double(k.hits),
      k.p50, k.mean, k.p999, k.worst, k.off, 100.0 * double(k.off) / double(k.compared));
  return k;
}

// Resampled from the truth depth: exact on smooth surfaces; what falls between raw pixels
// (thin stems, edges seen at a slant) cannot be known from the raw depth, and is rare.
TEST_F(ExportTraining, ResampledDisparityIsFocalTimesBaselineOverRenderedDepth) {
  const DisparityCheck k = check_disparity(out(), pair_names(), *renderer_, scene_->projector);
  EXPECT_GT(k.compared, k.hits * 3 / 4);
  EXPECT_EQ(k.value_on_miss, 0u);
  EXPECT_LT(k.p50, 1e-4);
  EXPECT_LT(double(k.off), 0.002 * double(k.compared)) << "max error " << k.worst << " px";
}

// Rendered for the rectified camera (what --scene does): f * B / Z everywhere there is a hit.
TEST_F(ExportTraining, RenderedDisparityIsFocalTimesBaselineOverDepthEverywhere) {
  const DisparityCheck k =
      check_disparity(out_rendered(), pair_names(), *renderer_, scene_->projector);
  EXPECT_EQ(k.compared, k.hits);
  EXPECT_EQ(k.value_on_miss, 0u);
  EXPECT_EQ(k.off, 0u) << "max error " << k.worst << " px";
  // and the resampled export agrees with it wherever that one has a value
  std::size_t both = 0, differ = 0;
  for (const auto& p : pair_names())
    for (const auto& id : view_ids(p)) {
      const cv::Mat a =
          cv::imread(out() + "/stereo/" + p + "/" + id + "/disp0.pfm", cv::IMREAD_UNCHANGED);
      const cv::Mat b = cv::imread(out_rendered() + "/stereo/" + p + "/" + id + "/disp0.pfm",
                                   cv::IMREAD_UNCHANGED);
      for (int v = 0; v < a.rows; ++v)
        for (int u = 0; u < a.cols; ++u) {
          if (!std::isfinite(a.at<float>(v, u))) continue;
          ++both;
          differ += std::abs(a.at<float>(v, u) - b.at<float>(v, u)) > 0.01f;
        }
    }
  EXPECT_LT(double(differ), 0.002 * double(both));
  std::ifstream readme(out_rendered() + "/README");
  std::stringstream text;
  text << readme.rdbuf();
  EXPECT_NE(text.str().find("rendered for each rectified left camera"), std::string::npos);
}

TEST_F(ExportTraining, ARendererOfAnotherWorldIsRefused) {
  evg::mapper::TrainingExportOptions options;
  options.render_source = "elsewhere.scene";
  options.render_depth = [&](const evg::CameraModel& m, const evg::Pose& T) {
    evg::ImageF d = renderer_->render_linear(m, T, std::nullopt, scene_->projector).depth;
    for (float& z : d.data) z *= 1.01f;
    return d;
  };
  try {
    (void)evg::mapper::export_training(dataset(), tmp_->file("other"), options);
    ADD_FAILURE() << "accepted";
  } catch (const evg::InputError& e) {
    EXPECT_EQ(e.key(), "--scene");
    EXPECT_EQ(e.file(), "elsewhere.scene");
  }
  EXPECT_FALSE(fs::exists(tmp_->file("other")));
}

// A truth point (rendered afresh for the rectified left camera) seen at (u, v) lands, in the
// raw right camera rectified by OpenCV with the exported YAML (K, D, R, P), at (u - d, v), d
// the exported disparity.
TEST_F(ExportTraining, RowsAlignInTheRectifiedRightImageByOpenCV) {
  for (const std::string& export_dir : {out(), out_rendered()}) {
    double worst_y = 0, worst_x = 0;
    std::size_t points = 0, with_disparity = 0, off = 0;
    for (const auto& p : pair_names()) {
      const std::string right = p.substr(p.find('_') + 1);
      const YAML::Node y = YAML::LoadFile(export_dir + "/calibration/" + p + "/right.yaml");
      const cv::Mat K = yaml_matrix(y["camera_matrix"]),
                    D = yaml_matrix(y["distortion_coefficients"]),
                    R = yaml_matrix(y["rectification_matrix"]),
                    P = yaml_matrix(y["projection_matrix"]);
      const auto rect_poses = read_tum(export_dir + "/poses/" + p + ".txt");
      const auto right_poses = read_tum(export_dir + "/poses/" + right + ".txt");
      for (const auto& id : view_ids(p)) {
        const std::string dir = export_dir + "/stereo/" + p + "/" + id + "/";
        const Calib c = read_calib(dir + "calib.txt");
        const cv::Mat d = cv::imread(dir + "disp0.pfm", cv::IMREAD_UNCHANGED);
        const evg::CameraModel m = rectified_camera(c);
        const evg::Pose T_world_rect = rect_poses.at(view_index(id));
        const evg::ImageF Z =
            renderer_->render_linear(m, T_world_rect, std::nullopt, scene_->projector).depth;
        const evg::Pose T_right_rect = right_poses.at(view_index(id)).inverse() * T_world_rect;
        std::vector<cv::Point2d> raw;
        std::vector<cv::Point3d> at;  // u, v, disparity (NaN: none)
        for (int v = 0; v < d.rows; v += 2) {
          for (int u = 0; u < d.cols; u += 2) {
            const double z = Z.at(u, v);
            if (!(z > 0)) continue;
            const evg::Vec3 X =
                T_right_rect * evg::Vec3((u - c.cx) / c.f * z, (v - c.cy) / c.f * z, z);
            if (X.z() <= 0.05) continue;
            std::vector<cv::Point3d> obj{{X.x(), X.y(), X.z()}};
            std::vector<cv::Point2d> img;
            cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, img);
            if (img[0].x < 0 || img[0].y < 0 || img[0].x > c.width - 1 || img[0].y > c.height - 1)
              continue;  // outside the raw right image
            raw.push_back(img[0]);
            const float disp = d.at<float>(v, u);
            at.emplace_back(u, v, std::isfinite(disp) ? double(disp) : std::nan(""));
          }
        }
        std::vector<cv::Point2d> rect;
        cv::undistortPoints(
            raw, rect, K, D, R, P,
            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
        for (std::size_t i = 0; i < rect.size(); ++i) {
          worst_y = std::max(worst_y, std::abs(rect[i].y - at[i].y));
          if (std::isnan(at[i].z)) continue;
          const double ex = std::abs(rect[i].x - (at[i].x - at[i].z));
          off += ex > 0.01;
          if (ex <= 0.01) worst_x = std::max(worst_x, ex);
          ++with_disparity;
        }
        points += rect.size();
      }
    }
    std::printf(
        "%s: rows: %zu truth points, max |y_right - y_left| %.2e px; %zu with "
        "disparity, |x_right - (u - d)| over 0.01 px at %zu, max %.2e px among the rest\n",
        fs::path(export_dir).filename().c_str(), points, worst_y, with_disparity, off, worst_x);
    ASSERT_GT(points, 1000u);
    EXPECT_LT(worst_y, 0.5);
    if (export_dir == out_rendered()) {
      EXPECT_EQ(off, 0u);
    } else {
      EXPECT_LT(double(off), 0.002 * double(with_disparity));  // sub-pixel structures
    }
  }
}

// OpenCV's own rectification from the exported YAML gives the exported images.
TEST_F(ExportTraining, RectifiedImagesMatchOpenCVRemapOfTheRawOnes) {
  for (const auto& p : pair_names()) {
    const std::string left = p.substr(0, p.find('_')), right = p.substr(p.find('_') + 1);
    const std::string id = view_ids(p).front();
    for (int side = 0; side < 2; ++side) {
      const YAML::Node y =
          YAML::LoadFile(out() + "/calibration/" + p + (side ? "/right.yaml" : "/left.yaml"));
      const cv::Mat K = yaml_matrix(y["camera_matrix"]),
                    D = yaml_matrix(y["distortion_coefficients"]),
                    R = yaml_matrix(y["rectification_matrix"]),
                    P = yaml_matrix(y["projection_matrix"]);
      const cv::Mat raw = cv::imread(out() + "/views/" + id + "/" + (side ? right : left) + ".png",
                                     cv::IMREAD_UNCHANGED);
      const cv::Mat mine =
          cv::imread(out() + "/stereo/" + p + "/" + id + (side ? "/im1.png" : "/im0.png"),
                     cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(raw.empty());
      ASSERT_EQ(mine.size(), raw.size());
      cv::Mat mapx, mapy, theirs;
      cv::initUndistortRectifyMap(K, D, R, P, raw.size(), CV_32FC1, mapx, mapy);
      cv::remap(raw, theirs, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
      double sum = 0;
      std::size_t n = 0;
      for (int v = 0; v < raw.rows; ++v)
        for (int u = 0; u < raw.cols; ++u) {
          const float x = mapx.at<float>(v, u), yy = mapy.at<float>(v, u);
          if (x < 1 || yy < 1 || x > raw.cols - 2 || yy > raw.rows - 2) continue;
          for (int ch = 0; ch < 3; ++ch)
            sum +=
                std::abs(int(mine.at<cv::Vec3b>(v, u)[ch]) - int(theirs.at<cv::Vec3b>(v, u)[ch]));
          ++n;
        }
      ASSERT_GT(n, std::size_t(raw.total() / 2)) << p;
      EXPECT_LT(sum / double(3 * n), 1.0)
          << p << " side " << side << ": mean grey-level difference";
    }
  }
}

TEST_F(ExportTraining, OpenCVReadsEveryImageAndTheEncodingsAgree) {
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(out())) {
    const std::string ext = e.path().extension();
    if (ext != ".png" && ext != ".pfm" && ext != ".exr") continue;
    const cv::Mat m = cv::imread(e.path(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(m.empty()) << e.path();
    const std::string name = e.path().filename();
    if (name.find("_mm.png") != std::string::npos || name == "disp0_kitti.png" ||
        name.find("instance") != std::string::npos) {
      EXPECT_EQ(m.type(), CV_16UC1) << e.path();
    }
    if (ext == ".pfm" || ext == ".exr") {
      EXPECT_EQ(m.type(), CV_32FC1) << e.path();
    }
    ++files;
  }
  EXPECT_GT(files, 50u);
  for (const auto& p : pair_names()) {
    const std::string dir = out() + "/stereo/" + p + "/" + view_ids(p).front() + "/";
    const cv::Mat d = cv::imread(dir + "disp0.pfm", cv::IMREAD_UNCHANGED);
    const cv::Mat k = cv::imread(dir + "disp0_kitti.png", cv::IMREAD_UNCHANGED);
    const cv::Mat z = cv::imread(dir + "depth0.exr", cv::IMREAD_UNCHANGED);
    const cv::Mat mm = cv::imread(dir + "depth0_mm.png", cv::IMREAD_UNCHANGED);
    const Calib c = read_calib(dir + "calib.txt");
    const evg::ImageF mine = evg::mapper::read_pfm(dir + "disp0.pfm");
    for (int v = 0; v < d.rows; ++v)
      for (int u = 0; u < d.cols; ++u) {
        const float disp = d.at<float>(v, u);
        ASSERT_EQ(std::isfinite(disp), std::isfinite(mine.at(u, v)));
        if (!std::isfinite(disp)) {
          EXPECT_EQ(k.at<std::uint16_t>(v, u), 0);
          EXPECT_EQ(mm.at<std::uint16_t>(v, u), 0);
          EXPECT_EQ(z.at<float>(v, u), 0.0f);
          continue;
        }
        EXPECT_EQ(disp, mine.at(u, v));
        EXPECT_NEAR(k.at<std::uint16_t>(v, u) / 256.0, disp, 0.5 / 256 + 1e-6);
        EXPECT_NEAR(z.at<float>(v, u), c.f * c.baseline_m / disp, 1e-4);
        EXPECT_NEAR(mm.at<std::uint16_t>(v, u), 1000.0 * z.at<float>(v, u), 0.5 + 1e-3);
      }
  }
}

// Instance images: the raw ones are the renderer's, the rectified ones agree with a fresh
// render of the rectified left camera except where nearest-pixel resampling meets an object
// edge; an instance is there exactly where a material is; every id names an object.
TEST_F(ExportTraining, InstanceImagesNameTheSceneObjectsTheRaysHit) {
  const evg::io::DatasetTruth truth = evg::io::read_truth(dataset());
  ASSERT_EQ(truth.instance_names, scene_->world.objects);
  const std::string id0 = truth.views[0].id;
  const cv::Mat raw =
      cv::imread(out() + "/views/" + id0 + "/cam0_instance.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  const auto raw_render = renderer_->render_linear(
      truth.rig.cameras[0].model, truth.rig.T_world_camera(truth.views[0].T_world_rig, 0),
      std::nullopt, scene_->projector);
  std::size_t raw_same = 0;
  for (int v = 0; v < raw.rows; ++v)
    for (int u = 0; u < raw.cols; ++u)
      raw_same += raw.at<std::uint16_t>(v, u) == raw_render.instance.at(u, v);
  EXPECT_GE(double(raw_same), 0.999 * double(raw.total()));

  std::size_t compared = 0, same = 0;
  std::set<int> seen;
  for (const auto& p : pair_names()) {
    const auto poses = read_tum(out() + "/poses/" + p + ".txt");
    for (const auto& id : view_ids(p)) {
      const std::string dir = out() + "/stereo/" + p + "/" + id + "/";
      const cv::Mat inst = cv::imread(dir + "instance0.png", cv::IMREAD_UNCHANGED);
      const cv::Mat mat = cv::imread(dir + "material0.png", cv::IMREAD_UNCHANGED);
      ASSERT_EQ(inst.type(), CV_16UC1) << dir;
      ASSERT_EQ(inst.size(), mat.size()) << dir;
      const auto lin =
          renderer_->render_linear(rectified_camera(read_calib(dir + "calib.txt")),
                                   poses.at(view_index(id)), std::nullopt, scene_->projector);
      for (int v = 0; v < inst.rows; ++v)
        for (int u = 0; u < inst.cols; ++u) {
          const int i = inst.at<std::uint16_t>(v, u);
          ASSERT_EQ(i == 0, mat.at<std::uint8_t>(v, u) == 255) << dir << " " << u << "," << v;
          ASSERT_LE(i, int(truth.instance_names.size()));
          seen.insert(i);
          if (i == 0) continue;  // a miss, or outside the raw image (the rectified border)
          ++compared;
          same += i == lin.instance.at(u, v);
        }
    }
  }
  std::printf(
      "rectified instance ids equal to the rectified render at %.2f%% of %zu labelled "
      "pixels; "
      "%zu distinct ids\n",
      100.0 * double(same) / double(compared), compared, seen.size());
  EXPECT_GE(double(same), 0.98 * double(compared));
  EXPECT_GE(seen.size(), 6u);  // the quick hallway's views see walls, floor, ceiling, doors...
}

TEST_F(ExportTraining, RosYamlParsesWithTheTrueCalibration) {
  const evg::io::DatasetTruth truth = evg::io::read_truth(dataset());
  auto check_keys = [](const YAML::Node& y, const std::string& where) {
    for (const char* k :
         {"image_width", "image_height", "camera_name", "camera_matrix", "distortion_model",
          "distortion_coefficients", "rectification_matrix", "projection_matrix"})
      EXPECT_TRUE(y[k]) << where << ": " << k;
    EXPECT_EQ(y["distortion_model"].as<std::string>(), "plumb_bob") << where;
    EXPECT_EQ(y["camera_matrix"]["rows"].as<int>(), 3);
    EXPECT_EQ(y["projection_matrix"]["cols"].as<int>(), 4);
    EXPECT_EQ(y["distortion_coefficients"]["cols"].as<int>(), 5);
    const cv::Mat R = yaml_matrix(y["rectification_matrix"]);
    EXPECT_LT(cv::norm(R * R.t() - cv::Mat::eye(3, 3, CV_64F)), 1e-9) << where;
  };
  for (const auto& cam : truth.rig.cameras) {
    const std::string path = out() + "/calibration/" + cam.name + ".yaml";
    const YAML::Node y = YAML::LoadFile(path);
    check_keys(y, path);
    EXPECT_EQ(y["camera_name"].as<std::string>(), cam.name);
    EXPECT_EQ(y["image_width"].as<int>(), cam.model.width);
    EXPECT_EQ(y["image_height"].as<int>(), cam.model.height);
    const auto K = y["camera_matrix"]["data"].as<std::vector<double>>();
    EXPECT_NEAR(K[0], cam.model.fx, 1e-9);
    EXPECT_NEAR(K[2], cam.model.cx, 1e-9);
    EXPECT_NEAR(K[5], cam.model.cy, 1e-9);
    EXPECT_NEAR(y["distortion_coefficients"]["data"][0].as<double>(), cam.model.k1, 1e-12);
  }
  for (const auto& p : pair_names()) {
    const YAML::Node l = YAML::LoadFile(out() + "/calibration/" + p + "/left.yaml");
    const YAML::Node r = YAML::LoadFile(out() + "/calibration/" + p + "/right.yaml");
    check_keys(l, p + "/left.yaml");
    check_keys(r, p + "/right.yaml");
    const Calib c = read_calib(out() + "/stereo/" + p + "/" + view_ids(p).front() + "/calib.txt");
    const auto P = r["projection_matrix"]["data"].as<std::vector<double>>();
    EXPECT_NEAR(P[0], c.f, 1e-6);
    EXPECT_NEAR(P[3], -c.f * c.baseline_m, 1e-6) << p;
    EXPECT_EQ(l["projection_matrix"]["data"][3].as<double>(), 0.0);
  }
}

TEST_F(ExportTraining, RefusesAnOutputInsideTheDataSetNamingIt) {
  for (const std::string& bad :
       {dataset() + "/training", dataset(), dataset() + "/", tmp_->path()}) {
    try {
      (void)evg::mapper::export_training(dataset(), bad, {});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const evg::InputError& e) {
      EXPECT_EQ(e.key(), "--out");
      EXPECT_EQ(e.file(), bad);
    }
  }
  EXPECT_FALSE(fs::exists(dataset() + "/training"));
  EXPECT_TRUE(fs::exists(dataset() + "/dataset.json"));
  EXPECT_TRUE(fs::exists(out() + "/README"));
}

TEST(Pfm, OpenCVReadsItTopRowFirstWithInfinity) {
  evg::test::TempDir tmp;
  evg::ImageF img(3, 2, 1, 0.0f);
  img.at(0, 0) = 1.5f;
  img.at(2, 1) = std::numeric_limits<float>::infinity();
  img.at(1, 1) = 42.25f;
  evg::mapper::write_pfm(tmp.file("a.pfm"), img);
  std::ifstream f(tmp.file("a.pfm"), std::ios::binary);
  std::string head(12, '\0');
  f.read(head.data(), 12);
  EXPECT_EQ(head, "Pf\n3 2\n-1.0\n");
  const cv::Mat m = cv::imread(tmp.file("a.pfm"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(m.type(), CV_32FC1);
  EXPECT_EQ(m.at<float>(0, 0), 1.5f);
  EXPECT_EQ(m.at<float>(1, 1), 42.25f);
  EXPECT_TRUE(std::isinf(m.at<float>(1, 2)));
  EXPECT_EQ(evg::mapper::read_pfm(tmp.file("a.pfm")).data, img.data);
}

}  // namespace
