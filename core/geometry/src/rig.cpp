#include "evg/core/rig.hpp"

#include <cmath>

#include "evg/core/error.hpp"

namespace evg {

void EquilateralRigParams::validate() const {
  if (!(baseline_m > 0 && baseline_m < 2))
    throw InputError("rig", 0, "baseline", "must be in (0, 2) m");
  if (!(hfov_rad > 0.05 && hfov_rad < 3.0))
    throw InputError("rig", 0, "hfov", "must be in (3, 170) degrees");
  CameraModel::ideal(width, height, hfov_rad).validate("rig");
}

Rig make_equilateral_rig(const EquilateralRigParams& p) {
  p.validate();
  const double b = p.baseline_m;
  const double h = b * std::sqrt(3.0) / 2.0;
  // Body-frame (y left, z up) corners around the centroid.
  const Vec3 corners[3] = {Vec3(0, b / 2, -h / 3), Vec3(0, -b / 2, -h / 3), Vec3(0, 0, 2 * h / 3)};
  const Mat3 R = rotation_from_ypr(0.0, p.pitch_rad, 0.0) * R_body_optical();
  Rig rig;
  for (int i = 0; i < 3; ++i) {
    RigCamera c;
    c.name = "cam" + std::to_string(i);
    c.model = CameraModel::ideal(p.width, p.height, p.hfov_rad);
    c.T_rig_camera.setIdentity();
    c.T_rig_camera.linear() = R;
    c.T_rig_camera.translation() = corners[i];
    rig.cameras.push_back(c);
  }
  return rig;
}

}  // namespace evg
