#pragma once
// Dropping bodies under gravity onto fixed geometry until they come to rest (Bullet, private to
// the .cpp files). Deterministic: one thread, a fixed step, no clock (docs/physics.md).
#include <vector>

#include "evg/physics/bodies.hpp"

namespace evg::physics {

struct SettleParams {
  double time_step_s = 1.0 / 240;    ///< fixed simulation step [s]
  int max_steps = 4800;              ///< gives up (at_rest false) after this many steps
  double rest_linear_m_s = 0.005;    ///< at rest: over a window of rest_time_s, no body's centre
                                     ///< strays further than this x the window [m/s] ...
  double rest_angular_rad_s = 0.02;  ///< ... nor turns further than this x the window [rad/s]
  double friction = 0.6;             ///< Coulomb friction of every surface
  double restitution = 0.0;          ///< bounce of every surface
  double rest_time_s = 0.25;         ///< the window the rest criterion is judged over [s]
  double gravity_m_s2 = 9.81;        ///< along -z
  /// Resistance to rolling and to spinning on a contact, as a lever [m] (Bullet's rolling and
  /// spinning friction), for bodies with a cylinder or hull part: without it a rounded body
  /// rocks and a bin spins on its base for ever.
  double rolling_friction_m = 0.005;
  /// Throws evg::InputError (file "settle", key = the field).
  void validate() const;
};

struct SettleResult {
  std::vector<Pose> T_world_body;  ///< settled pose of each body, in input order
  int steps = 0;                   ///< steps simulated
  bool at_rest = false;            ///< the rest criterion held when the run stopped
  double max_linear_m_s = 0;       ///< over the last window: furthest stray / window [m/s]
  double max_penetration_m = 0;    ///< deepest contact at the end (body-body, body-static) [m]
  double max_angular_rad_s = 0;    ///< over the last window: furthest turn / window [rad/s]
};

/// Drops `bodies` from their T_world_body under gravity onto `statics` (and each other) until
/// all are at rest or max_steps ran out. Throws evg::InputError for a bad body, mesh or param.
[[nodiscard]] SettleResult settle(const std::vector<StaticMesh>& statics,
                                  const std::vector<Body>& bodies, const SettleParams& = {});

/// Convex hull of a model's vertices, reduced to at most `max_points` of its own vertices
/// (the extremes along x, y and z always among them, so the hull's bounding box is kept).
/// Throws evg::InputError (file "hull") for fewer than four non-coplanar finite vertices or
/// max_points below 8.
[[nodiscard]] ConvexPart hull_part(const std::vector<Eigen::Vector3f>& vertices,
                                   int max_points = 64);

}  // namespace evg::physics
