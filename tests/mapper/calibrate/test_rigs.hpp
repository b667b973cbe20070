#pragma once
// The calibration tests' known miscalibration of a rig (small_equilateral_rig, mostly).
#include "evg/calibrate/self_calibration.hpp"
#include "evg/core/rig.hpp"

namespace evg::mapper::test {

/// Each camera off by a rotation, a focal and a k1 error of about `px` pixels at the corner,
/// with no common yaw or focal change (which nothing here can observe).
inline Rig miscalibrated(const Rig& truth, double px) {
  const CameraCorrection e[3] = {{Vec3(0.8, 0.0, -0.5) * px, 0.6 * px, -0.7 * px},
                                 {Vec3(-0.4, 0.9, 0.6) * px, -0.8 * px, 0.5 * px},
                                 {Vec3(0.3, -0.9, 0.2) * px, 0.2 * px, 0.9 * px}};
  Rig r = truth;
  for (int c = 0; c < 3; ++c) r.cameras[c] = apply_correction(truth.cameras[c], e[c]);
  return r;
}

}  // namespace evg::mapper::test
