// Two-camera stereo rectification of rig pairs and the resampling of one view into it.
#include <algorithm>
#include <cmath>
#include <limits>

#include "evg/core/error.hpp"
#include "evg/training/training.hpp"

namespace evg::mapper {
namespace {

constexpr float kNoDisparity = std::numeric_limits<float>::infinity();

bool inside(const CameraModel& m, const Vec2& p) {
  return p.x() >= -0.5 && p.y() >= -0.5 && p.x() <= m.width - 0.5 && p.y() <= m.height - 0.5;
}

/// Bilinear sample of an 8-bit image at raw pixel p (inside the image), all channels.
void sample_bilinear(const ImageU8& img, const Vec2& p, std::uint8_t* out) {
  const double x = std::clamp(p.x(), 0.0, double(img.width - 1));
  const double y = std::clamp(p.y(), 0.0, double(img.height - 1));
  const int x0 = std::min(int(x), img.width - 2 < 0 ? 0 : img.width - 2);
  const int y0 = std::min(int(y), img.height - 2 < 0 ? 0 : img.height - 2);
  const int x1 = std::min(x0 + 1, img.width - 1), y1 = std::min(y0 + 1, img.height - 1);
  const double ax = x - x0, ay = y - y0;
  for (int c = 0; c < img.channels; ++c) {
    const double top = (1 - ax) * img.at(x0, y0, c) + ax * img.at(x1, y0, c);
    const double bottom = (1 - ax) * img.at(x0, y1, c) + ax * img.at(x1, y1, c);
    out[c] = std::uint8_t(std::clamp(std::lround((1 - ay) * top + ay * bottom), 0L, 255L));
  }
}

/// Inverse depth of the raw depth image at p, interpolated bilinearly when the 2 x 2 pixels
/// around p lie on one smooth surface: finite, affine within `tol` (inverse-depth units), and
/// along each row and column the slope across the cell agrees with the slope of a
/// neighbouring cell (a depth edge has a jump there that neither neighbour shares).
bool sample_inverse_depth(const ImageF& depth, const Vec2& p, double tol, double& inv_out) {
  const int w = depth.width, h = depth.height;
  if (w < 2 || h < 2) return false;
  const int x0 = std::clamp(int(std::floor(p.x())), 0, w - 2);
  const int y0 = std::clamp(int(std::floor(p.y())), 0, h - 2);
  const double ax = p.x() - x0, ay = p.y() - y0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto inv = [&](int x, int y) -> double {
    if (x < 0 || y < 0 || x >= w || y >= h) return nan;
    const float z = depth.at(x, y);
    return z > 0 ? 1.0 / double(z) : nan;
  };
  const double i00 = inv(x0, y0), i10 = inv(x0 + 1, y0), i01 = inv(x0, y0 + 1),
               i11 = inv(x0 + 1, y0 + 1);
  if (!(std::isfinite(i00) && std::isfinite(i10) && std::isfinite(i01) && std::isfinite(i11)))
    return false;
  if (std::abs(i00 + i11 - i10 - i01) > tol) return false;
  // slope across the cell between a and b, against the slopes before a and after b
  auto smooth = [&](double before, double a, double b, double after) {
    const double s = b - a;
    const bool has_before = std::isfinite(before), has_after = std::isfinite(after);
    if (!has_before && !has_after) return false;
    return (has_before && std::abs(s - (a - before)) <= tol) ||
           (has_after && std::abs(s - (after - b)) <= tol);
  };
  for (int y = y0; y <= y0 + 1; ++y)
    if (!smooth(inv(x0 - 1, y), inv(x0, y), inv(x0 + 1, y), inv(x0 + 2, y))) return false;
  for (int x = x0; x <= x0 + 1; ++x)
    if (!smooth(inv(x, y0 - 1), inv(x, y0), inv(x, y0 + 1), inv(x, y0 + 2))) return false;
  const double top = (1 - ax) * i00 + ax * i10, bottom = (1 - ax) * i01 + ax * i11;
  inv_out = (1 - ay) * top + ay * bottom;
  return inv_out > 0;
}

template <class T>
void check_size(const CameraModel& m, const Image<T>& img, const char* what) {
  if (!img.empty() && (img.width != m.width || img.height != m.height))
    throw ShapeError(std::string("training export: ") + what + " image is " +
                     std::to_string(img.width) + " x " + std::to_string(img.height) +
                     ", the calibration says " + std::to_string(m.width) + " x " +
                     std::to_string(m.height));
}

}  // namespace

std::vector<PairRectification> rectify_pairs(const Rig& rig) {
  std::vector<PairRectification> pairs;
  for (std::size_t i = 0; i < rig.size(); ++i) {
    for (std::size_t j = i + 1; j < rig.size(); ++j) {
      std::size_t a = i, b = j;
      const Vec3 ci = rig.cameras[i].T_rig_camera.translation();
      const Vec3 cj = rig.cameras[j].T_rig_camera.translation();
      if ((cj - ci).norm() < 1e-6)
        throw InputError("rig", 0, rig.cameras[j].name, "camera centres coincide: no baseline");
      const Mat3 Ri = rig.cameras[i].T_rig_camera.linear();
      if ((Ri.transpose() * (cj - ci)).x() < 0) std::swap(a, b);
      const RigCamera& L = rig.cameras[a];
      const RigCamera& R = rig.cameras[b];
      if (L.model.width != R.model.width || L.model.height != R.model.height)
        throw InputError("rig", 0, R.name, "cameras of a pair differ in image size");
      const Vec3 cl = L.T_rig_camera.translation(), cr = R.T_rig_camera.translation();
      const Mat3 Rl = L.T_rig_camera.linear(), Rr = R.T_rig_camera.linear();
      const Vec3 x = (cr - cl).normalized();
      const Vec3 zm = Rl.col(2) + Rr.col(2);
      const Vec3 z = (zm - zm.dot(x) * x).normalized();
      const Vec3 y = z.cross(x);
      Mat3 R_rig_rect;
      R_rig_rect.col(0) = x;
      R_rig_rect.col(1) = y;
      R_rig_rect.col(2) = z;

      PairRectification p;
      p.name = L.name + "_" + R.name;
      p.left = a;
      p.right = b;
      p.baseline_m = (cr - cl).norm();
      p.R_left_rect = Rl.transpose() * R_rig_rect;
      p.R_right_rect = Rr.transpose() * R_rig_rect;
      p.T_rig_rect = Pose::Identity();
      p.T_rig_rect.linear() = R_rig_rect;
      p.T_rig_rect.translation() = cl;
      CameraModel m;
      m.width = L.model.width;
      m.height = L.model.height;
      const double f = 0.25 * (L.model.fx + L.model.fy + R.model.fx + R.model.fy);
      m.fx = m.fy = f;
      m.cx = 0.5 * (m.width - 1);
      m.cy = 0.5 * (m.height - 1);
      m.k1 = m.k2 = 0.0;
      p.rectified = m;
      pairs.push_back(p);
    }
  }
  return pairs;
}

RectifiedPair rectify_view(const PairRectification& pair, const Rig& rig,
                           const RawCameraImages& left, const RawCameraImages& right,
                           double edge_tolerance_px, const ImageF* rendered_depth) {
  const CameraModel& ml = rig.cameras.at(pair.left).model;
  const CameraModel& mr = rig.cameras.at(pair.right).model;
  check_size(ml, left.plain, "left plain");
  check_size(ml, left.textured, "left textured");
  check_size(ml, left.material, "left material");
  check_size(ml, left.instance, "left instance");
  check_size(mr, right.plain, "right plain");
  check_size(mr, right.textured, "right textured");
  if (left.depth.width != ml.width || left.depth.height != ml.height)
    throw ShapeError("training export: the left depth image does not match the calibration");
  const bool textured = !left.textured.empty() && !right.textured.empty();
  const CameraModel& m = pair.rectified;
  if (rendered_depth && (rendered_depth->width != m.width || rendered_depth->height != m.height ||
                         rendered_depth->channels != 1))
    throw ShapeError("training export: the rendered depth does not match the rectified camera");
  const int w = m.width, h = m.height;
  const double fB = m.fx * pair.baseline_m;
  const double tol = edge_tolerance_px / fB;  // disparity tolerance in inverse depth

  RectifiedPair out;
  const int cl = std::max(1, left.plain.channels), cr = std::max(1, right.plain.channels);
  out.left = ImageU8(w, h, cl, 0);
  out.right = ImageU8(w, h, cr, 0);
  if (textured) {
    out.left_textured = ImageU8(w, h, left.textured.channels, 0);
    out.right_textured = ImageU8(w, h, right.textured.channels, 0);
  }
  out.disparity = ImageF(w, h, 1, kNoDisparity);
  out.depth = ImageF(w, h, 1, 0.0f);
  out.material = ImageU8(w, h, 1, 255);
  if (!left.instance.empty()) out.instance = ImageU16(w, h, 1, 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Vec3 r((u - m.cx) / m.fx, (v - m.cy) / m.fy, 1.0);
      const Vec3 dl = pair.R_left_rect * r;
      if (dl.z() > 1e-6) {
        const Vec2 pl = ml.project(dl).value();
        if (inside(ml, pl)) {
          if (!left.plain.empty()) sample_bilinear(left.plain, pl, &out.left.at(u, v));
          if (textured) sample_bilinear(left.textured, pl, &out.left_textured.at(u, v));
          // Labels are not blended: the nearest raw pixel's.
          const int xn = std::clamp(int(std::lround(pl.x())), 0, ml.width - 1);
          const int yn = std::clamp(int(std::lround(pl.y())), 0, ml.height - 1);
          if (!left.material.empty()) out.material.at(u, v) = left.material.at(xn, yn);
          if (!left.instance.empty()) out.instance.at(u, v) = left.instance.at(xn, yn);
          double inv = 0;
          if (!rendered_depth && sample_inverse_depth(left.depth, pl, tol, inv)) {
            const double Z = (1.0 / inv) / dl.z();  // z-depth in the rectified left frame
            out.depth.at(u, v) = float(Z);
            out.disparity.at(u, v) = float(fB / Z);
          }
        }
      }
      const Vec3 dr = pair.R_right_rect * r;
      if (dr.z() > 1e-6) {
        const Vec2 pr = mr.project(dr).value();
        if (inside(mr, pr)) {
          if (!right.plain.empty()) sample_bilinear(right.plain, pr, &out.right.at(u, v));
          if (textured) sample_bilinear(right.textured, pr, &out.right_textured.at(u, v));
        }
      }
    }
  }
  if (rendered_depth) {
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const float Z = rendered_depth->at(u, v);
        if (!(Z > 0)) continue;
        out.depth.at(u, v) = Z;
        out.disparity.at(u, v) = float(fB / double(Z));
      }
  }
  return out;
}

}  // namespace evg::mapper
