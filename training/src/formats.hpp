#pragma once
// The file formats of the training export (private): depth in mm and KITTI disparity as 16-bit
// images (written by evg::io), ROS camera YAML, Middlebury calib.txt (TUM trajectory lines:
// evg/io/trajectory_io.hpp).
#include <string>

#include "evg/core/camera.hpp"
#include "evg/core/image.hpp"

namespace evg::mapper::detail {

/// z-depth [m] (0 = none) -> millimetres, REP 118: 0 = no value (also beyond 65.535 m).
Image<std::uint16_t> depth_to_mm(const ImageF& depth);
/// disparity [px] (+inf = none) -> KITTI: round(d * 256), 0 = no value.
Image<std::uint16_t> disparity_to_kitti(const ImageF& disparity);

/// ROS camera_calibration_parsers YAML. R: rectification (raw camera -> rectified frame),
/// P: 3 x 4 projection of the rectified camera.
void write_ros_camera_yaml(const std::string& path, const std::string& camera_name,
                           const CameraModel& raw, const Mat3& R,
                           const Eigen::Matrix<double, 3, 4>& P);

/// Middlebury calib.txt for a rectified pair sharing `m` (doffs 0).
void write_middlebury_calib(const std::string& path, const CameraModel& m, double baseline_m,
                            const ImageF& disparity);

/// Writes a whole text file; throws evg::IoError.
void write_text(const std::string& path, const std::string& text);

}  // namespace evg::mapper::detail
