#include "evg/stereo/interest.hpp"

#include <tbb/parallel_for.h>
#include <tbb/scalable_allocator.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <utility>

#include "evg/core/error.hpp"

namespace evg::mapper {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Mat3 intrinsics(const CameraModel& m) {
  Mat3 K;
  K << m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1;
  return K;
}

// Whether direction `dir_rig` (a point at infinity) projects inside camera `cam`.
bool sees_direction(const Rig& rig, int cam, const Vec3& dir_rig, double margin_px) {
  const RigCamera& c = rig.cameras[cam];
  const Vec3 d = c.T_rig_camera.linear().transpose() * dir_rig;
  if (d.z() <= 1e-9) return false;
  const Vec2 px(c.model.fx * d.x() / d.z() + c.model.cx, c.model.fy * d.y() / d.z() + c.model.cy);
  return c.model.in_image(px, margin_px);
}

// Larger nearest visible range of the ray from `cam` over the other cameras.
double ray_score(const Rig& rig, const std::vector<int>& cameras, int cam, const Vec3& dir_rig,
                 double margin_px, double max_range_m) {
  if (!sees_direction(rig, cam, dir_rig, margin_px)) return kInf;
  double worst = 0.0;
  for (int other : cameras)
    if (other != cam)
      worst =
          std::max(worst, nearest_visible_range(rig, cam, other, dir_rig, margin_px, max_range_m));
  return worst;
}

// Summed-area table of one channel (and of its square), (w+1) x (h+1).
// (tbbmalloc keeps these scratch tables for the next view instead of faulting fresh pages in.)
struct Integral {
  using Table = std::vector<double, tbb::scalable_allocator<double>>;
  int w = 0;
  Table sum, sq;
  double box(const Table& t, int x0, int y0, int x1, int y1) const {
    const auto at = [&](int x, int y) { return t[std::size_t(y) * (w + 1) + x]; };
    return at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0);
  }
};

Integral integral(const MatchImage& image, int c) {
  Integral I;
  I.w = image.width;
  const std::size_t n = std::size_t(image.width + 1) * (image.height + 1);
  I.sum.assign(n, 0.0);
  I.sq.assign(n, 0.0);
  for (int y = 0; y < image.height; ++y) {
    double row = 0, row_sq = 0;
    for (int x = 0; x < image.width; ++x) {
      const double v = image.at(x, y)[c];
      row += v;
      row_sq += v * v;
      const std::size_t k = std::size_t(y + 1) * (I.w + 1) + x + 1;
      I.sum[k] = I.sum[k - (I.w + 1)] + row;
      I.sq[k] = I.sq[k - (I.w + 1)] + row_sq;
    }
  }
  return I;
}

// Strict maximum of its box: ties go to the pixel that comes first in raster order.
bool is_local_max(const ImageF& var, int x, int y, int r) {
  const float v = var.at(x, y);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if ((dx == 0 && dy == 0) || xx < 0 || yy < 0 || xx >= var.width || yy >= var.height) continue;
      const float q = var.at(xx, yy);
      const bool before = dy < 0 || (dy == 0 && dx < 0);
      if (before ? q >= v : q > v) return false;
    }
  return true;
}

// Strongest first; ties in camera and raster order (deterministic).
bool stronger(const InterestPoint& a, const InterestPoint& b) {
  if (a.variance != b.variance) return a.variance > b.variance;
  if (a.slot != b.slot) return a.slot < b.slot;
  return a.y != b.y ? a.y < b.y : a.x < b.x;
}

// From points sorted strongest first: every cell's strongest, then every cell's second, and
// so on, each round strongest first. A budget then takes the best of every cell before the
// second best of any, so textured regions cannot crowd out the rest of the view.
std::vector<InterestPoint> round_robin_over_cells(const std::vector<InterestPoint>& sorted,
                                                  int cell_px) {
  std::map<std::tuple<int, int, int>, int> taken;  // per (slot, cell x, cell y)
  std::vector<std::pair<int, std::size_t>> keyed;  // (round, rank overall)
  keyed.reserve(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const InterestPoint& p = sorted[i];
    keyed.emplace_back(taken[{p.slot, p.x / cell_px, p.y / cell_px}]++, i);
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<InterestPoint> out;
  out.reserve(sorted.size());
  for (const auto& k : keyed) out.push_back(sorted[k.second]);
  return out;
}

}  // namespace

double nearest_visible_range(const Rig& rig, int from, int to, const Vec3& dir_rig,
                             double margin_px, double max_range_m) {
  const RigCamera& target = rig.cameras.at(to);
  const Mat3 KR = intrinsics(target.model) * target.T_rig_camera.linear().transpose();
  const Vec3 e =
      KR * (rig.cameras.at(from).T_rig_camera.translation() - target.T_rig_camera.translation());
  const Vec3 v = KR * dir_rig;
  // Projective pixel e + r v; each image edge is a linear constraint alpha + beta r >= 0.
  const double lo_u = -0.5 + margin_px, hi_u = target.model.width - 0.5 - margin_px;
  const double lo_v = -0.5 + margin_px, hi_v = target.model.height - 0.5 - margin_px;
  const double alpha[5] = {e.z() - 1e-6, e.x() - lo_u * e.z(), hi_u * e.z() - e.x(),
                           e.y() - lo_v * e.z(), hi_v * e.z() - e.y()};
  const double beta[5] = {v.z(), v.x() - lo_u * v.z(), hi_u * v.z() - v.x(), v.y() - lo_v * v.z(),
                          hi_v * v.z() - v.y()};
  double r_lo = 0.0, r_hi = kInf;
  for (int k = 0; k < 5; ++k) {
    if (beta[k] > 0) {
      r_lo = std::max(r_lo, -alpha[k] / beta[k]);
    } else if (beta[k] < 0) {
      r_hi = std::min(r_hi, -alpha[k] / beta[k]);
    } else if (alpha[k] < 0) {
      return kInf;
    }
  }
  return (r_hi < max_range_m || r_lo > r_hi) ? kInf : r_lo;
}

SectorMaps assign_sectors(const Rig& rig, const std::vector<int>& cameras, double margin_px,
                          double max_range_m) {
  SectorMaps maps;
  maps.cameras = cameras;
  for (int cam : cameras) {
    const RigCamera& c = rig.cameras.at(cam);
    Image<std::uint8_t> owner(c.model.width, c.model.height, 1, kNoOwner);
    tbb::parallel_for(0, c.model.height, [&](int v) {
      for (int u = 0; u < c.model.width; ++u) {
        const Vec3 dir = c.T_rig_camera.linear() * c.model.ray(Vec2(u, v));
        double best = kInf;
        for (int k : cameras) {
          const double s = ray_score(rig, cameras, k, dir, margin_px, max_range_m);
          if (s < best) best = s, owner.at(u, v) = std::uint8_t(k);
        }
      }
    });
    maps.owner.push_back(std::move(owner));
  }
  return maps;
}

ImageF colour_variance(const MatchImage& image, int radius) {
  ImageF var(image.width, image.height, 1, 0.0f);
  for (int c = 0; c < image.channels; ++c) {
    const Integral I = integral(image, c);
    tbb::parallel_for(0, image.height, [&](int y) {
      const int y0 = std::max(0, y - radius), y1 = std::min(image.height, y + radius + 1);
      for (int x = 0; x < image.width; ++x) {
        const int x0 = std::max(0, x - radius), x1 = std::min(image.width, x + radius + 1);
        const double n = double(x1 - x0) * (y1 - y0);
        const double mean = I.box(I.sum, x0, y0, x1, y1) / n;
        const double v = I.box(I.sq, x0, y0, x1, y1) / n - mean * mean;
        var.at(x, y) += float(std::max(0.0, v));
      }
    });
  }
  return var;
}

std::vector<InterestPoint> pick_interest_points(const std::vector<MatchImage>& images,
                                                const SectorMaps& sectors,
                                                const StereoParams& params, int margin_px) {
  if (images.size() != sectors.cameras.size())
    throw ShapeError("interest: " + std::to_string(images.size()) + " images for " +
                     std::to_string(sectors.cameras.size()) + " cameras");
  // Cameras side by side; each camera's maxima in raster order, then one sort (a total order).
  std::vector<std::vector<InterestPoint>> per_slot(images.size());
  tbb::parallel_for(std::size_t(0), images.size(), [&](std::size_t slot) {
    const ImageF var = colour_variance(images[slot], params.variance_radius_px);
    const auto& owner = sectors.owner[slot];
    const int cam = sectors.cameras[slot];
    for (int y = margin_px; y < var.height - margin_px; ++y)
      for (int x = margin_px; x < var.width - margin_px; ++x)
        if (owner.at(x, y) == cam && var.at(x, y) >= params.min_variance &&
            is_local_max(var, x, y, params.nms_radius_px))
          per_slot[slot].push_back({int(slot), x, y, var.at(x, y)});
  });
  std::vector<InterestPoint> points;
  for (const auto& p : per_slot) points.insert(points.end(), p.begin(), p.end());
  std::sort(points.begin(), points.end(), stronger);
  if (params.spread_cell_px > 0) points = round_robin_over_cells(points, params.spread_cell_px);
  if (points.size() > std::size_t(params.max_features)) points.resize(params.max_features);
  return points;
}

ImageU8 sector_picture(const SectorMaps& sectors, const std::vector<ImageU8>& rectified_rgb) {
  static const std::uint8_t kTint[6][3] = {{230, 40, 40},  {40, 200, 40},  {50, 80, 230},
                                           {220, 200, 30}, {200, 40, 200}, {30, 200, 200}};
  int total_w = 0, max_h = 0;
  for (const auto& o : sectors.owner) total_w += o.width, max_h = std::max(max_h, o.height);
  ImageU8 out(total_w, max_h, 3, 0);
  int x_off = 0;
  for (std::size_t s = 0; s < sectors.owner.size(); ++s) {
    const auto& owner = sectors.owner[s];
    const ImageU8* bg =
        s < rectified_rgb.size() && !rectified_rgb[s].empty() ? &rectified_rgb[s] : nullptr;
    for (int y = 0; y < owner.height; ++y)
      for (int x = 0; x < owner.width; ++x) {
        const auto it =
            std::find(sectors.cameras.begin(), sectors.cameras.end(), int(owner.at(x, y)));
        const int k = it == sectors.cameras.end() ? -1 : int(it - sectors.cameras.begin()) % 6;
        float grey = 128;
        if (bg) grey = (bg->at(x, y, 0) + bg->at(x, y, 1) + bg->at(x, y, 2)) / 3.0f;
        for (int c = 0; c < 3; ++c) {
          const float tint = k < 0 ? 40.0f : kTint[k][c];
          out.at(x_off + x, y, c) = std::uint8_t(0.45f * grey + 0.55f * tint);
        }
      }
    x_off += owner.width;
  }
  return out;
}

}  // namespace evg::mapper
