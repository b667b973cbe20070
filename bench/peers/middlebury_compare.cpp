// Real images: our matcher on the Middlebury pairs (cones, reindeer; rectified, binocular)
// beside OpenCV's StereoSGBM at the same pixels. OpenCV is used here only, never by the library.
//   middlebury_compare [DATA_DIR]   (default: ../shared/data/middlebury beside the repository)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "evg/io/image_io.hpp"
#include "evg/stereo/stereo.hpp"

namespace {

using evg::ImageU8;

struct PairSpec {
  const char* name;
  const char* left;
  const char* right;
  const char* gt_left;
  const char* gt_right;
  double scale;  ///< ground truth value / scale = disparity [px]
};

// A binocular rig for rectified images: focal f, baseline b, so that z = f b / disparity.
constexpr double kF = 1000.0, kB = 0.1;

evg::Rig pair_rig(int w, int h) {
  evg::Rig rig;
  for (int i = 0; i < 2; ++i) {
    evg::RigCamera c;
    c.name = i ? "right" : "left";
    c.model.width = w, c.model.height = h;
    c.model.fx = c.model.fy = kF;
    c.model.cx = 0.5 * (w - 1), c.model.cy = 0.5 * (h - 1);
    c.T_rig_camera.setIdentity();
    c.T_rig_camera.translation() = evg::Vec3(i * kB, 0, 0);  // optical x: right
    rig.cameras.push_back(c);
  }
  return rig;
}

cv::Mat to_mat(const ImageU8& img) {
  cv::Mat m(img.height, img.width, CV_8UC3);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c)  // OpenCV wants BGR
        m.at<cv::Vec3b>(y, x)[2 - c] = img.at(x, y, img.channels >= 3 ? c : 0);
  return m;
}

// SGBM disparity [px] with `ref` as the reference view; `ref_is_left` says which way it runs.
cv::Mat sgbm(const cv::Mat& left, const cv::Mat& right, bool ref_is_left, int max_disp) {
  const int block = 5;
  auto matcher =
      cv::StereoSGBM::create(0, max_disp, block, 8 * 3 * block * block, 32 * 3 * block * block, 1,
                             63, 10, 100, 32, cv::StereoSGBM::MODE_HH);
  cv::Mat disp16, out;
  if (ref_is_left) {
    matcher->compute(left, right, disp16);
  } else {  // mirror both so the right view becomes a left reference
    cv::Mat lf, rf;
    cv::flip(right, lf, 1), cv::flip(left, rf, 1);
    matcher->compute(lf, rf, disp16);
    cv::flip(disp16, disp16, 1);
  }
  disp16.convertTo(out, CV_32F, 1.0 / 16.0);
  return out;
}

struct Tally {
  std::size_t n = 0, bad1 = 0, bad2 = 0, invalid = 0;
  void add(double err, bool valid) {
    ++n;
    if (!valid) return ++invalid, ++bad1, void(++bad2);
    bad1 += err > 1.0, bad2 += err > 2.0;
  }
  [[nodiscard]] double f(std::size_t k) const { return n ? 100.0 * double(k) / double(n) : 0; }
};

void run_pair(const std::string& dir, const PairSpec& p) {
  const std::string base = dir + "/" + p.name + "/";
  const std::vector<ImageU8> raw = {evg::io::read_image_u8(base + p.left),
                                    evg::io::read_image_u8(base + p.right)};
  const ImageU8 gt[2] = {evg::io::read_image_u8(base + p.gt_left),
                         evg::io::read_image_u8(base + p.gt_right)};
  const int w = raw[0].width, h = raw[0].height;
  int max_gt = 0;
  for (auto v : gt[0].data) max_gt = std::max<int>(max_gt, v);
  const double max_disp = max_gt / p.scale + 8;
  evg::mapper::StereoParams params;
  params.min_range_m = kF * kB / max_disp;
  params.max_range_m = kF * kB / 2.0;
  params.voxel_m = 1e-4;  // pixel steps everywhere: there is no grid here
  const auto t0 = std::chrono::steady_clock::now();
  const evg::mapper::StereoRanger ranger(pair_rig(w, h), params);
  const auto ranges = ranger.range_images(raw, evg::Pose::Identity(), p.name);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int sgbm_range = 16 * int(std::ceil(max_disp / 16.0));
  const cv::Mat L = to_mat(raw[0]), R = to_mat(raw[1]);
  const cv::Mat sg[2] = {sgbm(L, R, true, sgbm_range), sgbm(L, R, false, sgbm_range)};
  Tally ours, theirs;
  std::size_t no_gt = 0;
  for (const auto& f : ranges.features) {
    const int x = int(f.pixel.x()), y = int(f.pixel.y());
    const double d_gt = gt[f.camera].at(x, y, 0) / p.scale;
    if (gt[f.camera].at(x, y, 0) == 0) {
      ++no_gt;
      continue;
    }
    const evg::Vec3 d = f.direction_world;  // camera frame = rig frame here
    const double z = f.best_range() * d.z() / d.norm();
    ours.add(std::abs(kF * kB / z - d_gt), f.best >= 0 && z > 0);
    const float s = sg[f.camera].at<float>(y, x);
    theirs.add(std::abs(s - d_gt), s >= 0);
  }
  std::printf("| %s | %dx%d | %zu | %zu | %.1f%% | %.1f%% | %.1f%% | %.1f%% | %.1f%% | %.2f s |\n",
              p.name, w, h, ranges.features.size(), ours.n, ours.f(ours.bad1), ours.f(ours.bad2),
              theirs.f(theirs.bad1), theirs.f(theirs.bad2), theirs.f(theirs.invalid), secs);
  std::fprintf(stderr, "%s: %zu features without ground truth left out\n", p.name, no_gt);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : EVG_SOURCE_DIR "/../shared/data/middlebury";
  const PairSpec pairs[] = {{"cones", "im2.png", "im6.png", "disp2.png", "disp6.png", 4.0},
                            {"reindeer", "view1.png", "view5.png", "disp1.png", "disp5.png", 2.0}};
  std::printf(
      "| pair | size | features | with truth | ours >1 px | ours >2 px | SGBM >1 px | "
      "SGBM >2 px | SGBM invalid | our time |\n|---|---|---|---|---|---|---|---|---|---|\n");
  try {
    for (const auto& p : pairs) run_pair(dir, p);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "middlebury_compare: %s\n", e.what());
    return 1;
  }
  return 0;
}
