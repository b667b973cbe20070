// Self-calibration: the bundle adjustment on exact synthetic correspondences (what it can and
// cannot observe), bad input, and the whole loop on a rendered corridor whose reported rig is
// off by about two pixels.
#include "evg/calibrate/self_calibration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "evg/core/error.hpp"
#include "evg/stereo/stereo.hpp"
#include "evg/testing/stereo_synthetic.hpp"
#include "test_rigs.hpp"

namespace evg::mapper {
namespace {

using test::miscalibrated;

/// Points in front of the rig (a floor 0.5 m below it and scattered points up to 5 m),
/// observed exactly by `truth`, as the matcher would hand them over.
std::vector<RigCorrespondence> exact_observations(const Rig& truth, int n, bool with_floor) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<RigCorrespondence> obs;
  while (int(obs.size()) < n) {
    const bool floor = with_floor && obs.size() % 3 == 0;
    const double x = 0.8 + 4.0 * u(rng);
    Vec3 p(x, (u(rng) - 0.5) * x, floor ? -0.5 : (u(rng) - 0.5) * 0.7 * x);
    RigCorrespondence c;
    for (int cam = 0; cam < 3; ++cam) {
      const auto px =
          truth.cameras[cam].model.project(truth.cameras[cam].T_rig_camera.inverse() * p);
      if (!px || !truth.cameras[cam].model.in_image(*px)) break;
      c.cameras.push_back(cam);
      c.raw_pixels.push_back(*px);
    }
    if (c.cameras.size() != 3) continue;
    c.p_rig = p * 1.03;  // a slightly wrong range to start from
    c.on_floor = floor;
    c.floor_offset_m = 0.5;  // rig frame up = world up; rig 0.5 m above the floor
    obs.push_back(c);
  }
  return obs;
}

/// Largest distance over the image between where `a` and `b` see the same points at 1-6 m.
double max_projection_gap_px(const Rig& a, const Rig& b) {
  double worst = 0;
  for (int cam = 0; cam < 3; ++cam)
    for (double d : {1.0, 2.0, 6.0})
      for (int j = 0; j <= 4; ++j)
        for (int i = 0; i <= 4; ++i) {
          const CameraModel& m = b.cameras[cam].model;
          const Vec2 px(m.width * i / 4.0 * 0.9 + 0.05 * m.width,
                        m.height * j / 4.0 * 0.9 + 0.05 * m.height);
          const Vec3 ray = m.ray(px);
          const Vec3 p_rig = b.cameras[cam].T_rig_camera * (ray * d / ray.z());
          const auto q =
              a.cameras[cam].model.project(a.cameras[cam].T_rig_camera.inverse() * p_rig);
          if (q) worst = std::max(worst, (*q - px).norm());
        }
  return worst;
}

TEST(RefineRig, FloorPointsRecoverEveryCameraButTheCommonYaw) {
  const Rig truth = small_equilateral_rig();
  const Rig reported = miscalibrated(truth, 2.0);
  ASSERT_GT(max_projection_gap_px(truth, reported), 2.0);
  SelfCalibrationParams params;
  params.iterations = 40;
  params.prior_px = 50;  // weak: what the data alone determine
  const RigRefinement r = refine_rig(reported, exact_observations(truth, 600, true), params);
  EXPECT_GT(r.rms_before_px, 0.5);
  EXPECT_LT(r.rms_after_px, 0.02);
  EXPECT_LT(max_projection_gap_px(truth, r.rig), 0.1);
}

TEST(RefineRig, WithoutFloorTheResidualStillVanishes) {
  const Rig truth = small_equilateral_rig();
  const Rig reported = miscalibrated(truth, 2.0);
  SelfCalibrationParams params;
  params.iterations = 40;
  const RigRefinement r = refine_rig(reported, exact_observations(truth, 600, false), params);
  EXPECT_GT(r.rms_before_px, 0.5);
  EXPECT_LT(r.rms_after_px, 0.05);
  ASSERT_EQ(r.corrections.size(), 3u);
  // The gauge: the mean rotation and the mean focal change stay those of the reported rig.
  Vec3 mean_rotation = Vec3::Zero();
  double mean_focal = 0;
  for (const auto& c : r.corrections) mean_rotation += c.rotation_px, mean_focal += c.focal_px;
  EXPECT_LT(mean_rotation.norm(), 1e-2);
  EXPECT_LT(std::abs(mean_focal), 1e-2);
}

TEST(RefineRig, RefusesTooFewMatchesAndUnknownCameras) {
  const Rig rig = small_equilateral_rig();
  auto obs = exact_observations(rig, 10, false);
  EXPECT_THROW((void)refine_rig(rig, obs, SelfCalibrationParams{}), InputError);
  obs = exact_observations(rig, 50, false);
  obs[3].cameras[1] = 7;
  EXPECT_THROW((void)refine_rig(rig, obs, SelfCalibrationParams{}), InputError);
  SelfCalibrationParams bad;
  bad.huber_px = 0;
  EXPECT_THROW(bad.validate(), InputError);
}

/// Fraction of features within one pixel of disparity of the rendered depth.
double correct_fraction(const std::vector<RangedFeature>& features, const Rig& ranged_with,
                        const Rig& truth, const SyntheticShot& shot, const Pose& T_world_rig) {
  int correct = 0;
  for (const RangedFeature& f : features) {
    const RigCamera& cam = ranged_with.cameras[f.camera];
    const Vec3 p_rig =
        T_world_rig.inverse() * (f.origin_world + double(f.best_range()) * f.direction_world);
    const RigCamera& real = truth.cameras[f.camera];
    const Vec3 p_cam = real.T_rig_camera.inverse() * p_rig;
    // The truth at the raw pixel the feature came from.
    const Vec2 raw = cam.model.raw_pixel_of_ideal(f.pixel);
    const int u = int(std::lround(raw.x())), v = int(std::lround(raw.y()));
    const double z_true = shot.depth[f.camera].at(u, v);
    correct +=
        f.best >= 0 && std::abs(p_cam.z() - z_true) <= z_true * z_true / (cam.model.fx * 0.12);
  }
  return features.empty() ? 0.0 : double(correct) / features.size();
}

TEST(SelfCalibration, CorridorMatchesBringTheRigBack) {
  const Rig truth = small_equilateral_rig();
  const Rig reported = miscalibrated(truth, 0.8);
  const double floor_z = -0.5;
  SyntheticScene scene = SyntheticScene::corridor(floor_z, 4.0, 1.0);
  for (SyntheticPlane& p : scene.planes) p.texture_cell_m = 0.03;  // like the projector's mottle
  SelfCalibrationParams params;
  params.stereo.max_features = 1500;
  // Three glimpses looking 15 degrees down, straight and 25 degrees to either side: one view of
  // three planes leaves the weak modes (common pitch against k1 and focal) poorly determined.
  std::vector<Pose> poses;
  for (double yaw : {0.0, 0.44, -0.44}) {
    Pose T = Pose::Identity();
    T.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(0.26, Vec3::UnitY()))
                     .toRotationMatrix();
    poses.push_back(T);
  }
  std::vector<SyntheticShot> shots;
  for (const Pose& T : poses) shots.push_back(render_synthetic(scene, truth, T));
  // Matches every glimpse with `rig`; returns the correspondences and the correct fraction.
  auto match = [&](const Rig& rig, std::vector<RigCorrespondence>& obs) {
    const StereoRanger ranger(rig, params.stereo);
    double correct = 0;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const MatchView view = ranger.prepare(shots[k].images, poses[k]);
      const auto features = ranger.match(view);
      correct += correct_fraction(features, rig, truth, shots[k], poses[k]) / poses.size();
      auto found =
          find_correspondences(rig, view, ranger.setup(), features, poses[k], floor_z, params);
      obs.insert(obs.end(), found.begin(), found.end());
    }
    return correct;
  };
  std::vector<RigCorrespondence> obs, unused;
  const double correct_before = match(reported, obs);
  ASSERT_GT(obs.size(), 500u);
  const RigRefinement r = refine_rig(reported, obs, params);
  EXPECT_LT(r.rms_after_px, 0.5 * r.rms_before_px);
  const double correct_after = match(r.rig, unused);
  EXPECT_GT(correct_after, correct_before + 0.05);
  EXPECT_GT(correct_after, 0.9);
}

}  // namespace
}  // namespace evg::mapper
