#pragma once
// Analytic stereo scenes for tests and benchmarks: procedurally textured planes rendered
// exactly (with the rig's distortion) for any rig, with their true z-depth.
#include <cstdint>
#include <vector>

#include "evg/core/image.hpp"
#include "evg/core/match_curve.hpp"
#include "evg/core/rig.hpp"

namespace evg::mapper {

/// A textured plane through `point` with unit `normal`; texture coordinates along `axis_u`
/// and normal x axis_u. The texture is smooth value noise with cells of `texture_cell_m`.
struct SyntheticPlane {
  Vec3 point{3, 0, 0};
  Vec3 normal{-1, 0, 0};
  Vec3 axis_u{0, 1, 0};
  double texture_cell_m = 0.01;  ///< noise lattice spacing [m]
  double contrast = 1.0;         ///< 1: texture spans about 0..255
  std::uint32_t seed = 1;
};

struct SyntheticScene {
  std::vector<SyntheticPlane> planes;
  /// A wall facing the rig's +x axis at `distance_m`.
  static SyntheticScene wall(double distance_m, double texture_cell_m = 0.01);
  /// A floor at z = floor_z, a wall ahead at x = ahead_m and side walls at y = +-half_width_m.
  static SyntheticScene corridor(double floor_z, double ahead_m, double half_width_m);
};

/// Per-camera photometric and geometric imperfections of a synthetic shot.
struct SyntheticCameraEffects {
  double brightness = 0.0;  ///< added to every channel [grey levels]
  Vec2 shift_px{0, 0};      ///< the image content moves by this much (uncalibrated shift) [px]
};

struct SyntheticShot {
  std::vector<ImageU8> images;  ///< per camera, RGB
  std::vector<ImageF> depth;    ///< per camera, z-depth [m], 0 where nothing was hit
};

/// Renders every camera of `rig` (with its distortion) at `T_world_rig`, 2x2 supersampled.
[[nodiscard]] SyntheticShot render_synthetic(
    const SyntheticScene& scene, const Rig& rig, const Pose& T_world_rig,
    const std::vector<SyntheticCameraEffects>& effects = {});

/// Fraction of `ranges`' features whose best z-depth lies within `tol_px` pixels of disparity
/// of the shot's truth at the feature's pixel (dz = z^2 / (fx b), b the interest camera's
/// longest baseline), the shot taken at `T_world_rig`; features whose pixel saw nothing are
/// left out, features without a best range count as wrong.
[[nodiscard]] double synthetic_correct_fraction(const ViewRanges& ranges, const Rig& rig,
                                                const SyntheticShot& shot,
                                                const Pose& T_world_rig = Pose::Identity(),
                                                double tol_px = 1.0);

/// The equilateral rig at 320 x 240: the tests' rig, small enough to range whole views fast.
[[nodiscard]] Rig small_equilateral_rig();

}  // namespace evg::mapper
