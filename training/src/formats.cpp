#include "formats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/training/training.hpp"

namespace evg::mapper {

void write_pfm(const std::string& path, const ImageF& image) {
  if (image.channels != 1) throw ShapeError("write_pfm: one channel only");
  std::ofstream f(path, std::ios::binary);
  if (!f) throw IoError(path, "cannot open for writing");
  f << "Pf\n" << image.width << " " << image.height << "\n-1.0\n";
  static_assert(sizeof(float) == 4);
  for (int y = image.height - 1; y >= 0; --y) {
    // little-endian on disk; x86-64 and AArch64 Linux are little-endian hosts
    f.write(reinterpret_cast<const char*>(image.row(y)), std::streamsize(image.width) * 4);
  }
  f.flush();
  if (!f) throw IoError(path, "write failed");
}

ImageF read_pfm(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(path, "cannot open");
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  f >> magic >> w >> h >> scale;
  if (magic != "Pf" || w <= 0 || h <= 0 || scale >= 0)
    throw IoError(path, "not a one-channel little-endian PFM");
  f.get();  // the single whitespace after the scale
  ImageF img(w, h, 1);
  for (int y = h - 1; y >= 0; --y)
    f.read(reinterpret_cast<char*>(img.row(y)), std::streamsize(w) * 4);
  if (!f) throw IoError(path, "truncated PFM");
  return img;
}

namespace detail {

Image<std::uint16_t> depth_to_mm(const ImageF& depth) {
  Image<std::uint16_t> out(depth.width, depth.height, 1, 0);
  for (std::size_t i = 0; i < depth.data.size(); ++i) {
    const double mm = std::round(double(depth.data[i]) * 1000.0);
    if (depth.data[i] > 0 && mm >= 1 && mm <= 65535) out.data[i] = std::uint16_t(mm);
  }
  return out;
}

Image<std::uint16_t> disparity_to_kitti(const ImageF& disparity) {
  Image<std::uint16_t> out(disparity.width, disparity.height, 1, 0);
  for (std::size_t i = 0; i < disparity.data.size(); ++i) {
    const float d = disparity.data[i];
    if (!std::isfinite(d) || d <= 0) continue;
    out.data[i] = std::uint16_t(std::clamp(std::lround(double(d) * 256.0), 1L, 65535L));
  }
  return out;
}

namespace {
std::string matrix(const char* key, int rows, int cols, const double* row_major) {
  std::ostringstream s;
  s.precision(12);
  s << key << ":\n  rows: " << rows << "\n  cols: " << cols << "\n  data: [";
  for (int i = 0; i < rows * cols; ++i) s << (i ? ", " : "") << row_major[i];
  s << "]\n";
  return s.str();
}
}  // namespace

void write_ros_camera_yaml(const std::string& path, const std::string& camera_name,
                           const CameraModel& raw, const Mat3& R,
                           const Eigen::Matrix<double, 3, 4>& P) {
  std::ostringstream s;
  s << "image_width: " << raw.width << "\nimage_height: " << raw.height
    << "\ncamera_name: " << camera_name << "\n";
  const double K[9] = {raw.fx, 0, raw.cx, 0, raw.fy, raw.cy, 0, 0, 1};
  s << matrix("camera_matrix", 3, 3, K);
  s << "distortion_model: plumb_bob\n";
  const double D[5] = {raw.k1, raw.k2, 0, 0, 0};
  s << matrix("distortion_coefficients", 1, 5, D);
  double Rm[9], Pm[12];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Rm[3 * r + c] = R(r, c);
    for (int c = 0; c < 4; ++c) Pm[4 * r + c] = P(r, c);
  }
  s << matrix("rectification_matrix", 3, 3, Rm);
  s << matrix("projection_matrix", 3, 4, Pm);
  write_text(path, s.str());
}

void write_middlebury_calib(const std::string& path, const CameraModel& m, double baseline_m,
                            const ImageF& disparity) {
  float vmin = std::numeric_limits<float>::infinity(), vmax = 0;
  for (float d : disparity.data) {
    if (!std::isfinite(d)) continue;
    vmin = std::min(vmin, d);
    vmax = std::max(vmax, d);
  }
  if (!std::isfinite(vmin)) vmin = 0;
  const int ndisp = std::max(16, int(std::ceil(vmax / 16.0)) * 16);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "cam0=[%.6f 0 %.6f; 0 %.6f %.6f; 0 0 1]\n"
                "cam1=[%.6f 0 %.6f; 0 %.6f %.6f; 0 0 1]\n"
                "doffs=0\nbaseline=%.6f\nwidth=%d\nheight=%d\nndisp=%d\nisint=0\n"
                "vmin=%d\nvmax=%d\n",
                m.fx, m.cx, m.fy, m.cy, m.fx, m.cx, m.fy, m.cy, baseline_m * 1000.0, m.width,
                m.height, ndisp, int(std::floor(vmin)), int(std::ceil(vmax)));
  write_text(path, buf);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw IoError(path, "cannot open for writing");
  f << text;
  f.flush();
  if (!f) throw IoError(path, "write failed");
}

}  // namespace detail
}  // namespace evg::mapper
