#pragma once
// The working points as local planes (docs/registration.md, "Point to plane on the hits"): the
// working views' stereo hits binned into voxels; a voxel with enough points lying flat enough
// keeps their plane. Point-to-plane registration against it has no pull along a surface, however
// unevenly the surface was seen.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/pose.hpp"

namespace evg::mapper {

// The voxel, gate and flatness were chosen on the drifting development hallway (seed 1) from
// 3, 4 and 8 cells, 2 and 3 voxels, and 0.08, 0.15, 0.3 and 0.5 (docs/registration.md).
struct PlaneTargetParams {
  int voxel_cells = 4;         ///< voxel edge on the finest level, in grid cells [cells]
  int min_points = 6;          ///< a voxel with fewer points keeps no plane [1]
  double max_flatness = 0.15;  ///< smallest / middle covariance eigenvalue, at most [1]
  double loss_voxels = 0.25;   ///< the robust loss turns at this share of the level's voxel [1]
  double gate_voxels = 2.0;  ///< a point further than this from its voxel's plane is unmatched [1]
  void validate(const std::string& where = "plane target") const;
};

/// A plane: a point on it and its unit normal.
struct LocalPlane {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
};

class PlaneTarget {
 public:
  /// Level l has voxels of 2^l times the finest's; `levels` 1 to 8. Throws evg::InputError.
  PlaneTarget(const std::vector<Vec3>& points, const GridSpec& spec, int levels,
              const PlaneTargetParams& params = {});

  [[nodiscard]] int levels() const { return int(levels_.size()); }
  [[nodiscard]] double voxel_size(int l) const { return levels_[std::size_t(l)].voxel; }
  [[nodiscard]] double loss_scale(int l) const { return params_.loss_voxels * voxel_size(l); }
  [[nodiscard]] double gate(int l) const { return params_.gate_voxels * voxel_size(l); }
  [[nodiscard]] std::size_t planes(int l) const { return levels_[std::size_t(l)].planes.size(); }
  /// The plane of the voxel holding working-frame point q on level l, if it keeps one.
  [[nodiscard]] const LocalPlane* plane_at(int l, const Vec3& q) const;

 private:
  struct Level {
    double voxel = 0;
    std::unordered_map<std::uint64_t, LocalPlane> planes;
  };
  [[nodiscard]] bool key(const Level& level, const Vec3& q, std::uint64_t* k) const;

  GridSpec spec_;
  PlaneTargetParams params_;
  std::vector<Level> levels_;
};

}  // namespace evg::mapper
