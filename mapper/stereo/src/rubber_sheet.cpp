#include "evg/stereo/rubber_sheet.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

#include "evg/core/error.hpp"

namespace evg::mapper {
namespace {

struct CellWeight {
  int cell = 0;
  double weight = 0;
};

// The four cells whose centres surround `pixel` and their bilinear weights (centres clamped at
// the border, so beyond the outer centres the field is constant).
std::array<CellWeight, 4> bilinear_cells(const RubberSheetField& f, const Vec2& pixel) {
  const double gx =
      std::clamp((pixel.x() + 0.5) * f.cells_x / f.width - 0.5, 0.0, double(f.cells_x - 1));
  const double gy =
      std::clamp((pixel.y() + 0.5) * f.cells_y / f.height - 0.5, 0.0, double(f.cells_y - 1));
  const int x0 = std::min(int(gx), f.cells_x - 1), y0 = std::min(int(gy), f.cells_y - 1);
  const int x1 = std::min(x0 + 1, f.cells_x - 1), y1 = std::min(y0 + 1, f.cells_y - 1);
  const double ax = gx - x0, ay = gy - y0;
  return {CellWeight{y0 * f.cells_x + x0, (1 - ax) * (1 - ay)},
          CellWeight{y0 * f.cells_x + x1, ax * (1 - ay)},
          CellWeight{y1 * f.cells_x + x0, (1 - ax) * ay}, CellWeight{y1 * f.cells_x + x1, ax * ay}};
}

}  // namespace

void RubberSheetParams::validate(const std::string& where) const {
  auto bad = [&](const char* key, const std::string& why) { throw InputError(where, 0, key, why); };
  if (cells_x < 1 || cells_x > 64) bad("cells_x", "must be in 1..64");
  if (cells_y < 1 || cells_y > 64) bad("cells_y", "must be in 1..64");
  if (!(memory >= 0 && memory <= 1)) bad("memory", "must be in 0..1");
  if (!(smoothness >= 0) || !std::isfinite(smoothness)) bad("smoothness", "must be >= 0");
  if (!(ridge > 0) || !std::isfinite(ridge)) bad("ridge", "must be positive");
  if (!(depth_mode_weight >= 0) || !std::isfinite(depth_mode_weight))
    bad("depth_mode_weight", "must be >= 0");
}

Vec2 RubberSheetField::at(const Vec2& pixel) const {
  if (offset.empty()) return Vec2(0, 0);
  Vec2 out(0, 0);
  for (const CellWeight& c : bilinear_cells(*this, pixel)) out += c.weight * offset[c.cell];
  return out;
}

Vec2 RubberSheetField::cell_centre(int cx, int cy) const {
  return Vec2((cx + 0.5) * width / cells_x - 0.5, (cy + 0.5) * height / cells_y - 0.5);
}

RubberSheet::RubberSheet(const Rig& rig, const std::vector<int>& cameras,
                         const RubberSheetParams& params)
    : cameras_(cameras), params_(params) {
  params.validate();
  if (cameras.size() < 2)
    throw InputError("rubber sheet", 0, "cameras", "needs two or more cameras");
  for (int cam : cameras) {
    if (cam < 0 || cam >= int(rig.size()))
      throw InputError("rubber sheet", 0, "cameras",
                       "camera " + std::to_string(cam) + " is not in the rig");
    RubberSheetField f;
    f.camera = cam;
    f.width = rig.cameras[cam].model.width;
    f.height = rig.cameras[cam].model.height;
    f.cells_x = params.cells_x;
    f.cells_y = params.cells_y;
    f.offset.assign(std::size_t(f.cells_x) * f.cells_y, Vec2(0, 0));
    f.support.assign(f.offset.size(), 0.0);
    fields_.push_back(f);
  }
  // The depth mode: a far point's pixel in camera c moves with the reference ray's inverse
  // depth along e_xy - p e_z, e = K R^T (C_ref - C_c) the reference centre's homogeneous pixel
  // (the epipole, scaled by the baseline), the same inverse depth for every camera.
  const RigCamera& ref = rig.cameras[std::size_t(cameras.front())];
  for (std::size_t slot = 0; slot < cameras.size(); ++slot) {
    const RigCamera& rc = rig.cameras[std::size_t(cameras[slot])];
    const CameraModel& m = rc.model;
    Mat3 K;
    K << m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1;
    const Vec3 e = K * rc.T_rig_camera.linear().transpose() *
                   (ref.T_rig_camera.translation() - rc.T_rig_camera.translation());
    std::vector<Vec2> mode;
    for (int cy = 0; cy < params.cells_y; ++cy)
      for (int cx = 0; cx < params.cells_x; ++cx) {
        const Vec2 p = fields_[slot].cell_centre(cx, cy);
        mode.push_back(Vec2(e.x() - p.x() * e.z(), e.y() - p.y() * e.z()));
      }
    depth_mode_.push_back(mode);
  }
  const std::size_t n = std::size_t(unknown(cameras.size(), 0, 0));
  normal_.assign(n * n, 0.0);
  rhs_.assign(n, 0.0);
}

int RubberSheet::unknown(std::size_t slot, int cell, int component) const {
  // The reference (slot 0) has no unknowns.
  return ((int(slot) - 1) * params_.cells_x * params_.cells_y + cell) * 2 + component;
}

Vec2 RubberSheet::offset(std::size_t slot, const Vec2& pixel) const {
  return fields_.at(slot).at(pixel);
}

void RubberSheet::add_view(const std::vector<FineMatch>& matches) {
  const std::size_t n = rhs_.size();
  for (double& v : normal_) v *= params_.memory;
  for (double& v : rhs_) v *= params_.memory;
  for (RubberSheetField& f : fields_)
    for (double& s : f.support) s *= params_.memory;
  // One sample: the row a (at most 16 unknowns) of n . (E_to(p_to) - E_from(p_from)) = y.
  std::array<int, 16> index{};
  std::array<double, 16> coeff{};
  long samples = 0;
  for (const FineMatch& m : matches) {
    if (m.from_slot < 0 || m.to_slot < 0) continue;
    const Vec2 normal(-m.track_direction.y(), m.track_direction.x());
    const double y = normal.dot(m.displacement + offset(std::size_t(m.to_slot), m.nominal) -
                                offset(std::size_t(m.from_slot), m.from_pixel));
    int terms = 0;
    const auto add_side = [&](int slot, const Vec2& pixel, double sign) {
      if (slot == 0) return;
      RubberSheetField& f = fields_[std::size_t(slot)];
      for (const CellWeight& c : bilinear_cells(f, pixel)) {
        f.support[std::size_t(c.cell)] += c.weight;
        for (int k = 0; k < 2; ++k) {
          index[terms] = unknown(std::size_t(slot), c.cell, k);
          coeff[terms] = sign * c.weight * normal[k];
          ++terms;
        }
      }
    };
    add_side(m.to_slot, m.nominal, 1.0);
    add_side(m.from_slot, m.from_pixel, -1.0);
    for (int a = 0; a < terms; ++a) {
      rhs_[std::size_t(index[a])] += coeff[a] * y;
      for (int b = 0; b < terms; ++b)
        normal_[std::size_t(index[a]) * n + std::size_t(index[b])] += coeff[a] * coeff[b];
    }
    ++samples;
  }
  last_samples_ = samples;
  total_samples_ += samples;
  ++views_;
  solve();
}

void RubberSheet::solve() {
  const int n = int(rhs_.size());
  Eigen::MatrixXd A = Eigen::Map<const Eigen::MatrixXd>(normal_.data(), n, n);
  const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(rhs_.data(), n);
  A.diagonal().array() += params_.ridge;
  const int cx = params_.cells_x, cy = params_.cells_y;
  const auto smooth = [&](std::size_t slot, int c0, int c1) {
    for (int k = 0; k < 2; ++k) {
      const int i = unknown(slot, c0, k), j = unknown(slot, c1, k);
      A(i, i) += params_.smoothness, A(j, j) += params_.smoothness;
      A(i, j) -= params_.smoothness, A(j, i) -= params_.smoothness;
    }
  };
  for (std::size_t slot = 1; slot < fields_.size(); ++slot)
    for (int y = 0; y < cy; ++y)
      for (int x = 0; x < cx; ++x) {
        if (x + 1 < cx) smooth(slot, y * cx + x, y * cx + x + 1);
        if (y + 1 < cy) smooth(slot, y * cx + x, (y + 1) * cx + x);
      }
  // The depth mode of each cell, over all cameras' unknowns of that cell, held at zero.
  for (int c = 0; c < cx * cy; ++c) {
    double norm2 = 0;
    for (std::size_t slot = 1; slot < fields_.size(); ++slot)
      norm2 += depth_mode_[slot][std::size_t(c)].squaredNorm();
    if (!(norm2 > 0)) continue;
    for (std::size_t si = 1; si < fields_.size(); ++si)
      for (std::size_t sj = 1; sj < fields_.size(); ++sj)
        for (int ki = 0; ki < 2; ++ki)
          for (int kj = 0; kj < 2; ++kj)
            A(unknown(si, c, ki), unknown(sj, c, kj)) +=
                params_.depth_mode_weight * depth_mode_[si][std::size_t(c)][ki] *
                depth_mode_[sj][std::size_t(c)][kj] / norm2;
  }
  const Eigen::VectorXd x = A.ldlt().solve(b);
  for (std::size_t slot = 1; slot < fields_.size(); ++slot)
    for (int c = 0; c < cx * cy; ++c)
      fields_[slot].offset[std::size_t(c)] = Vec2(x(unknown(slot, c, 0)), x(unknown(slot, c, 1)));
}

}  // namespace evg::mapper
