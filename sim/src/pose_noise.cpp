#include "evg/sim/pose_noise.hpp"

#include <cmath>
#include <stdexcept>

#include "evg/io/pose_noise_spec.hpp"
#include "evg/sim/simulate_random.hpp"

namespace evg::sim {

std::vector<Pose> reported_poses(const std::vector<PlannedView>& views, const io::PoseNoise& n,
                                 std::uint64_t seed) {
  validate_pose_noise(n);
  std::vector<Pose> reported;
  reported.reserve(views.size());
  Vec3 drift_t = Vec3::Zero();             // accumulated world-frame position error [m]
  double drift_yaw = 0.0;                  // accumulated heading error [rad]
  int drift_stop = 0;                      // the stop the accumulated error belongs to
  std::vector<std::size_t> first_of_stop;  // index of each stop's first ground view
  for (std::size_t i = 0; i < views.size(); ++i) {
    const PlannedView& v = views[i];
    if (v.kind == io::ViewKind::kOverhead) {
      reported.push_back(v.T_world_rig);
      continue;
    }
    if (v.kind == io::ViewKind::kTraining) {  // rides the rig: its stop's first view's pose
      if (v.stop < 0 || std::size_t(v.stop) >= first_of_stop.size())
        throw std::logic_error("reported_poses: training view " + v.id + " of no earlier stop");
      reported.push_back(reported[first_of_stop[std::size_t(v.stop)]]);
      continue;
    }
    if (std::size_t(v.stop) >= first_of_stop.size()) first_of_stop.resize(v.stop + 1, i);
    for (; drift_stop < v.stop; ++drift_stop) {  // one walk step per stop, seeded by the stop
      SeededStream step(derive_seed(seed, {kStreamDrift, std::uint64_t(drift_stop + 1)}));
      drift_t.x() += n.drift_m_per_stop * step.normal();
      drift_t.y() += n.drift_m_per_stop * step.normal();
      drift_yaw += n.drift_rad_per_stop * step.normal();
    }
    Pose T = v.T_world_rig;
    T.linear() = Eigen::AngleAxisd(drift_yaw, Vec3::UnitZ()).toRotationMatrix() * T.linear();
    T.translation() += drift_t;
    if (n.stop_m > 0 || n.stop_rad > 0) {  // one error per stop, the same for all its views
      SeededStream stop(derive_seed(seed, {kStreamStopError, std::uint64_t(v.stop)}));
      Vec3 dt, w;
      for (int a = 0; a < 3; ++a) dt[a] = n.stop_m * stop.normal();
      for (int a = 0; a < 3; ++a) w[a] = n.stop_rad * stop.normal();
      if (w.norm() > 0)
        T.linear() = Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix() * T.linear();
      T.translation() += dt;
    }
    SeededStream jitter(derive_seed(seed, {kStreamJitter, i}));
    Vec3 dt, drot;
    for (int a = 0; a < 3; ++a) dt[a] = n.jitter_m * jitter.normal();
    for (int a = 0; a < 3; ++a) drot[a] = n.jitter_rad * jitter.normal();
    reported.push_back(perturb(T, dt, drot));
  }
  return reported;
}

}  // namespace evg::sim
