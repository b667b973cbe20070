#pragma once
// Pinhole camera with two-term radial distortion, in the optical frame (x right, y down,
// z forward). Pixel (u, v) = (0, 0) is the centre of the top-left pixel.
#include <optional>
#include <string>

#include "evg/core/pose.hpp"

namespace evg {

struct CameraModel {
  int width = 640;      ///< [px]
  int height = 480;     ///< [px]
  double fx = 554.256;  ///< focal length [px] (60 degrees horizontal field at 640 px)
  double fy = 554.256;  ///< [px]
  double cx = 319.5;    ///< principal point [px]
  double cy = 239.5;    ///< [px]
  double k1 = 0.0;      ///< radial distortion, r^2 term (normalised coordinates)
  double k2 = 0.0;      ///< radial distortion, r^4 term

  /// Throws evg::InputError naming the bad field.
  void validate(const std::string& where = "camera") const;

  /// Ideal camera of the given size and horizontal field of view [rad], no distortion.
  static CameraModel ideal(int width, int height, double hfov_rad);

  /// Same camera without distortion (what rectification maps to).
  CameraModel undistorted() const;

  /// The pixel of this (distorted) camera that sees what pixel `ideal` of undistorted() sees:
  /// what rectification samples.
  Vec2 raw_pixel_of_ideal(const Vec2& ideal) const;
  /// Normalised undistorted -> distorted coordinates.
  Vec2 distort(const Vec2& xy) const;
  /// Inverse of distort() by fixed-point iteration (converges for |k r^2| well below 1).
  Vec2 undistort(const Vec2& xy_distorted) const;

  /// Project a point in the optical frame to pixels; nullopt behind the camera.
  std::optional<Vec2> project(const Vec3& p_camera) const;
  /// Unit ray direction in the optical frame through pixel (u, v).
  Vec3 ray(const Vec2& pixel) const;
  bool in_image(const Vec2& pixel, double margin = 0.0) const;
};

}  // namespace evg
