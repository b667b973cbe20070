#include "evg/core/camera.hpp"

#include <cmath>

#include "evg/core/error.hpp"

namespace evg {

void CameraModel::validate(const std::string& where) const {
  auto bad = [&](const char* key, const std::string& why) { throw InputError(where, 0, key, why); };
  if (width <= 0 || width > 16384)
    bad("width", "must be in 1..16384, got " + std::to_string(width));
  if (height <= 0 || height > 16384)
    bad("height", "must be in 1..16384, got " + std::to_string(height));
  if (!(fx > 0) || !std::isfinite(fx)) bad("fx", "must be positive and finite");
  if (!(fy > 0) || !std::isfinite(fy)) bad("fy", "must be positive and finite");
  if (!std::isfinite(cx) || !std::isfinite(cy)) bad("cx", "principal point must be finite");
  if (std::abs(k1) > 1.0 || std::abs(k2) > 1.0) bad("k1", "distortion terms must be within +-1");
}

CameraModel CameraModel::ideal(int w, int h, double hfov_rad) {
  CameraModel c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = 0.5 * w / std::tan(0.5 * hfov_rad);
  c.cx = 0.5 * (w - 1);
  c.cy = 0.5 * (h - 1);
  return c;
}

CameraModel CameraModel::undistorted() const {
  CameraModel c = *this;
  c.k1 = c.k2 = 0.0;
  return c;
}

Vec2 CameraModel::distort(const Vec2& xy) const {
  const double r2 = xy.squaredNorm();
  return xy * (1.0 + r2 * (k1 + r2 * k2));
}

Vec2 CameraModel::raw_pixel_of_ideal(const Vec2& ideal) const {
  const Vec2 d = distort(Vec2((ideal.x() - cx) / fx, (ideal.y() - cy) / fy));
  return Vec2(fx * d.x() + cx, fy * d.y() + cy);
}

Vec2 CameraModel::undistort(const Vec2& xy_d) const {
  if (k1 == 0.0 && k2 == 0.0) return xy_d;
  Vec2 xy = xy_d;
  for (int i = 0; i < 20; ++i) {
    const double r2 = xy.squaredNorm();
    xy = xy_d / (1.0 + r2 * (k1 + r2 * k2));
  }
  return xy;
}

std::optional<Vec2> CameraModel::project(const Vec3& p) const {
  if (p.z() <= 1e-9) return std::nullopt;
  const Vec2 d = distort(Vec2(p.x() / p.z(), p.y() / p.z()));
  return Vec2(fx * d.x() + cx, fy * d.y() + cy);
}

Vec3 CameraModel::ray(const Vec2& pixel) const {
  const Vec2 xy = undistort(Vec2((pixel.x() - cx) / fx, (pixel.y() - cy) / fy));
  return Vec3(xy.x(), xy.y(), 1.0).normalized();
}

bool CameraModel::in_image(const Vec2& px, double margin) const {
  return px.x() >= -0.5 + margin && px.y() >= -0.5 + margin && px.x() <= width - 0.5 - margin &&
         px.y() <= height - 0.5 - margin;
}

}  // namespace evg
