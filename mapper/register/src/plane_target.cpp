// Local planes of a point cloud, per voxel and level, for point-to-plane registration.
#include "evg/register/plane_target.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "evg/core/error.hpp"

namespace evg::mapper {

void PlaneTargetParams::validate(const std::string& where) const {
  auto bad = [&](const char* key, const std::string& why) { throw InputError(where, 0, key, why); };
  if (voxel_cells < 1) bad("voxel_cells", "must be at least 1");
  if (min_points < 3) bad("min_points", "must be at least 3");
  if (!(max_flatness > 0 && max_flatness <= 1)) bad("max_flatness", "must be in (0, 1]");
  if (!(loss_voxels > 0)) bad("loss_voxels", "must be positive");
  if (!(gate_voxels > 0)) bad("gate_voxels", "must be positive");
}

bool PlaneTarget::key(const Level& level, const Vec3& q, std::uint64_t* k) const {
  const Vec3 u = (q - spec_.origin) / level.voxel;
  const Vec3 top = (spec_.dims.cast<double>() * spec_.cell_size / level.voxel).array().ceil();
  if (!((u.array() >= 0).all() && (u.array() < top.array()).all())) return false;
  *k = std::uint64_t(u.x()) | (std::uint64_t(u.y()) << 21) | (std::uint64_t(u.z()) << 42);
  return true;
}

PlaneTarget::PlaneTarget(const std::vector<Vec3>& points, const GridSpec& spec, int levels,
                         const PlaneTargetParams& params)
    : spec_(spec), params_(params) {
  spec.validate("plane target grid");
  params.validate();
  if (levels < 1 || levels > 8) throw InputError("plane target", 0, "levels", "must be 1 to 8");
  struct Moments {
    int n = 0;
    Vec3 anchor = Vec3::Zero();  // the first point: moments about it stay well conditioned
    Vec3 sum = Vec3::Zero();
    Mat3 outer = Mat3::Zero();
  };
  for (int l = 0; l < levels; ++l) {
    Level level;
    level.voxel = spec.cell_size * params_.voxel_cells * double(1 << l);
    std::unordered_map<std::uint64_t, Moments> moments;
    std::uint64_t k = 0;
    for (const Vec3& p : points) {
      if (!key(level, p, &k)) continue;
      Moments& m = moments[k];
      if (m.n == 0) m.anchor = p;
      const Vec3 d = p - m.anchor;
      ++m.n;
      m.sum += d;
      m.outer += d * d.transpose();
    }
    for (const auto& [voxel, m] : moments) {
      if (m.n < params_.min_points) continue;
      const Vec3 mean = m.sum / double(m.n);
      const Mat3 cov = m.outer / double(m.n) - mean * mean.transpose();
      const Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
      const Vec3 ev = es.eigenvalues();  // ascending
      if (!(ev[1] > 0) || ev[0] > params_.max_flatness * ev[1]) continue;
      level.planes.emplace(voxel, LocalPlane{m.anchor + mean, es.eigenvectors().col(0)});
    }
    levels_.push_back(std::move(level));
  }
}

const LocalPlane* PlaneTarget::plane_at(int l, const Vec3& q) const {
  const Level& level = levels_[std::size_t(l)];
  std::uint64_t k = 0;
  if (!key(level, q, &k)) return nullptr;
  const auto it = level.planes.find(k);
  return it == level.planes.end() ? nullptr : &it->second;
}

}  // namespace evg::mapper
