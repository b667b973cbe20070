#pragma once
// Training-data export (docs/training-data.md): a data set with its truth rewritten in the
// formats stereo and depth loaders read: rectified pairs with Middlebury PFM disparity and
// calib.txt (optionally KITTI 16-bit PNG), REP 118 16-bit depth, ROS camera YAML, TUM poses.
//
// Unlike the other mapper stages this one reads the data set's truth/ (true calibration, true
// poses, depth, material): it exports the truth, it does not map with it.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "evg/core/camera.hpp"
#include "evg/core/image.hpp"
#include "evg/core/progress.hpp"
#include "evg/core/rig.hpp"

namespace evg::mapper {

/// One two-camera stereo rectification of a rig pair: both cameras turned (about their own
/// centres) onto one image plane parallel to the baseline, rows along the baseline, sharing
/// the ideal pinhole `rectified` (no distortion, same f, same principal point: doffs = 0).
/// The right camera sits at +baseline along the rectified x axis of the left one, so a point
/// at z-depth Z (rectified left frame) has disparity u_left - u_right = f * B / Z.
struct PairRectification {
  std::string name;      ///< "cam0_cam1": left camera, then right
  std::size_t left = 0;  ///< rig camera index of the left camera
  std::size_t right = 1;
  CameraModel rectified;                 ///< ideal pinhole of both rectified images
  Mat3 R_left_rect = Mat3::Identity();   ///< rectified left frame -> raw left optical frame
  Mat3 R_right_rect = Mat3::Identity();  ///< rectified right frame -> raw right optical frame
  double baseline_m = 0.0;               ///< distance between the camera centres [m]
  Pose T_rig_rect = Pose::Identity();    ///< rectified left camera -> rig body frame
  [[nodiscard]] double focal_px() const { return rectified.fx; }
};

/// The rectification of every camera pair of the rig (i < j), left chosen so that the other
/// camera lies to its right (cam0_cam1, cam0_cam2, cam2_cam1 on the trinocular head).
/// Throws evg::InputError for coincident cameras or cameras of different sizes.
[[nodiscard]] std::vector<PairRectification> rectify_pairs(const Rig& rig);

/// One view of one pair, resampled into the rectified images.
struct RectifiedPair {
  ImageU8 left, right;                    ///< plain (regular light) RGB, bilinear
  ImageU8 left_textured, right_textured;  ///< projector-lit RGB; empty without textured input
  ImageF disparity;                       ///< left image, f * B / Z [px]; +inf where no value
  ImageF depth;       ///< left image, z-depth in the rectified left frame [m]; 0 where no value
  ImageU8 material;   ///< left image, material id (nearest raw pixel); 255 where none
  ImageU16 instance;  ///< left image, instance id (nearest raw pixel); 0 where none; empty
                      ///< when the raw left camera has no instance image
};

struct RawCameraImages {
  ImageU8 plain;      ///< 8-bit RGB as the data set holds it
  ImageU8 textured;   ///< may be empty
  ImageF depth;       ///< truth z-depth [m], 0 = miss
  ImageU8 material;   ///< truth material id, 255 = miss
  ImageU16 instance;  ///< truth instance id, 0 = miss; may be empty (schema 1 data set)
};

/// Resamples the raw images of `pair` through `rig` (the calibration the images were rendered
/// with). Disparity and depth come from the truth depth of the left camera: the depth along
/// each rectified ray is interpolated (inverse depth, bilinear) from the raw depth where the
/// 2 x 2 raw pixels around it lie on one smooth surface (slopes agree to
/// `edge_tolerance_px` of disparity); elsewhere (depth edges, misses, outside the raw image)
/// there is no value. A thin structure that falls between the raw pixels is missed that way;
/// `rendered_depth`, the z-depth rendered for the rectified left camera itself (same size as
/// `pair.rectified`), has no such gap: when given, disparity and depth come from it at every
/// pixel with a hit. Throws evg::ShapeError for images of the wrong size.
[[nodiscard]] RectifiedPair rectify_view(const PairRectification& pair, const Rig& rig,
                                         const RawCameraImages& left, const RawCameraImages& right,
                                         double edge_tolerance_px = 0.02,
                                         const ImageF* rendered_depth = nullptr);

/// Renders the z-depth [m] (0 = nothing hit) that a camera of `model` at `T_world_camera` sees
/// in the data set's world. The command line builds one from the scene (evg::sim); this
/// library does not link the simulator.
using DepthRenderFn = std::function<ImageF(const CameraModel& model, const Pose& T_world_camera)>;

struct TrainingExportOptions {
  bool middlebury = true;          ///< disp0.pfm + calib.txt per pair and view (always written)
  bool kitti = false;              ///< disp0_kitti.png as well (16-bit, disparity * 256, 0 = none)
  std::vector<std::size_t> views;  ///< data set view indices; empty: every ground view
  double edge_tolerance_px = 0.02;
  /// When set, each pair's disparity is rendered for its rectified left camera (exact
  /// f * B / Z at every pixel) instead of resampled from the raw depth. It is first checked
  /// against the data set: it must reproduce the truth depth of the first view's cameras.
  DepthRenderFn render_depth;
  std::string render_source;  ///< what render_depth renders (a scene file), for the README
  void validate() const;      ///< throws evg::InputError
};

struct TrainingExportResult {
  std::string out_dir;
  std::size_t views = 0;
  std::size_t pairs = 0;
  std::size_t files = 0;
  std::size_t disparity_pixels = 0;  ///< rectified left pixels, all pairs and views
  std::size_t disparity_valid = 0;   ///< of which have a value
  bool rendered = false;             ///< disparity rendered (render_depth) or resampled
  double render_check_max_m = 0.0;   ///< worst depth difference of the render check [m]
  double seconds = 0.0;
};

/// Exports the chosen views of the data set in `dataset_dir` (which must hold truth/) into
/// `out_dir`, built under `out_dir.partial-<pid>-<random>` and published into place whole
/// (replacing an older `out_dir`). Throws evg::InputError when `out_dir` equals or lies inside the
/// data set (or holds it), or a view is not a ground view; evg::IoError for unreadable inputs.
TrainingExportResult export_training(const std::string& dataset_dir, const std::string& out_dir,
                                     const TrainingExportOptions& options,
                                     const ProgressFn& progress = {});

/// Float PFM ("Pf", one channel), little-endian (negative scale), rows bottom to top.
void write_pfm(const std::string& path, const ImageF& image);
/// Reads a one-channel little-endian PFM written by write_pfm (top row first in memory).
[[nodiscard]] ImageF read_pfm(const std::string& path);

}  // namespace evg::mapper
