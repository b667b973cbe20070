#pragma once
// Geometry shared by the fast and the reference matcher: a feature's ray and its projective
// track e + r v in every other camera.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "evg/stereo/matcher.hpp"

namespace evg::mapper {

/// The projection of the point at range r along a feature's ray into one other camera.
struct Track {
  int slot = 0;     ///< the other camera
  Vec3 e{0, 0, 1};  ///< homogeneous pixel of the ray origin
  Vec3 v{0, 0, 0};  ///< homogeneous pixel of the ray direction
  [[nodiscard]] double depth(double r) const { return e.z() + r * v.z(); }
  [[nodiscard]] Vec2 pixel(double r) const {
    const double w = depth(r);
    return Vec2((e.x() + r * v.x()) / w, (e.y() + r * v.y()) / w);
  }
  /// Range increment from r that moves the pixel by exactly step_px (+inf if it never does).
  [[nodiscard]] double range_step(double r, double step_px) const {
    const double w = depth(r);
    const double g = Vec2(v.x() * e.z() - e.x() * v.z(), v.y() * e.z() - e.y() * v.z()).norm();
    // |p(r + d) - p(r)| = g d / (w (w + v_z d)) = step_px, solved for d.
    const double denom = g - step_px * w * v.z();
    return denom > 0 ? step_px * w * w / denom : std::numeric_limits<double>::infinity();
  }
  /// |d pixel / d r| at range r [px/m].
  [[nodiscard]] double rate(double r) const {
    const double w = depth(r);
    return Vec2(v.x() * e.z() - e.x() * v.z(), v.y() * e.z() - e.y() * v.z()).norm() / (w * w);
  }
};

/// Unit ray direction in the world through pixel (x, y) of slot `slot`'s ideal camera.
[[nodiscard]] Vec3 feature_direction(const MatchView& view, int slot, double x, double y);

/// The tracks of the ray from slot `slot` along `dir_world` in every other slot.
[[nodiscard]] std::vector<Track> feature_tracks(const MatchView& view, int slot,
                                                const Vec3& dir_world);

/// Integer offsets within the fine-search disc, |o| <= radius, centre first.
[[nodiscard]] std::vector<Eigen::Vector2i> fine_offsets(int radius);

/// std::lround (halves away from zero) for |v| < 2^31, inline: v - trunc(v) is exact.
[[nodiscard]] inline int round_to_int(double v) {
  const int t = int(v);
  const double rest = v - double(t);
  return t + (rest >= 0.5) - (rest <= -0.5);
}

/// Nearest integer pixel, and whether a window around it with the fine search fits in view.
[[nodiscard]] inline bool track_centre(const Vec2& px, int width, int height, int margin,
                                       Eigen::Vector2i* centre) {
  if (!(px.x() > -1e6 && px.x() < 1e6 && px.y() > -1e6 && px.y() < 1e6)) return false;
  const int x = round_to_int(px.x()), y = round_to_int(px.y());
  *centre = Eigen::Vector2i(x, y);
  return x >= margin && y >= margin && x < width - margin && y < height - margin;
}

}  // namespace evg::mapper
