#include "evg/mapper/evidence.hpp"

#include <algorithm>
#include <cmath>

#include "evg/core/error.hpp"

namespace evg::mapper {
namespace {

constexpr double kSigmaReach = 4.0;  // a peak's occupied evidence ends this many sigma away

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double half_width(const SensorModel& m, double cell, double tan_half_angle, double t,
                  double scale) {
  return std::max(m.min_half_width_cells * cell, scale * t * tan_half_angle);
}

// The farthest any part of the cone reaches sideways from its axis [m].
double lateral_reach(const EvidenceRay& ray, const SensorModel& m, double cell) {
  const double scale = std::max(1.0, m.occupied_lateral_scale);
  return half_width(m, cell, ray.tan_half_angle, ray.t_end, scale) + m.lateral_edge_cells * cell;
}

// Cell value from the backbone components at t and the distance rho from the axis.
double cone_value(const EvidenceRay& ray, const SensorModel& m, double cell, double t, double rho,
                  const BackboneSample& b) {
  const double edge = m.lateral_edge_cells * cell;
  const double w_occ = half_width(m, cell, ray.tan_half_angle, t, m.occupied_lateral_scale);
  const double w_emp = half_width(m, cell, ray.tan_half_angle, t, 1.0);
  return b.occupied * lateral_weight(rho, w_occ, edge) - b.empty * lateral_weight(rho, w_emp, edge);
}

// The backbone sampled every `step` metres from t_begin, for linear interpolation.
struct BackboneTable {
  double t0 = 0, step = 1;
  std::vector<float> occupied, empty;
  BackboneSample at(double t) const {
    const double x = (t - t0) / step;
    const int i = std::clamp(int(x), 0, int(occupied.size()) - 2);
    const double f = std::clamp(x - i, 0.0, 1.0);
    return {occupied[i] + f * (occupied[i + 1] - occupied[i]),
            empty[i] + f * (empty[i + 1] - empty[i])};
  }
};

// Tabulates the backbone: each peak touches only the samples within its reach; nearer samples
// get its full empty weight (the surface is surely beyond them).
BackboneTable tabulate(const EvidenceRay& ray, const SensorModel& m, double step) {
  BackboneTable tab;
  tab.t0 = ray.t_begin;
  tab.step = step;
  const int n = std::max(2, int(std::ceil((ray.t_end - ray.t_begin) / step)) + 2);
  tab.occupied.assign(n, 0.0f);
  tab.empty.assign(n, 0.0f);
  std::vector<double> empty_start(n + 1, 0.0);  // prefix sums of saturated empty weight
  for (const RangePeak& p : ray.peaks) {
    const double amp = m.occupied_weight * p.probability *
                       std::pow(m.range_sigma_min_m / p.sigma, m.occupied_sharpness);
    const double centre = p.range - m.empty_margin_sigmas * p.sigma;
    const double lo = std::min(p.range, centre) - 6.0 * p.sigma;
    const double hi = std::max(p.range + kSigmaReach * p.sigma, centre + 6.0 * p.sigma);
    const int i_lo = std::clamp(int(std::floor((lo - tab.t0) / step)), 0, n);
    const int i_hi = std::clamp(int(std::ceil((hi - tab.t0) / step)) + 1, 0, n);
    empty_start[0] += m.empty_weight * p.probability;
    empty_start[i_lo] -= m.empty_weight * p.probability;
    for (int i = i_lo; i < i_hi; ++i) {
      const double t = tab.t0 + i * step;
      const double z = (t - p.range) / p.sigma;
      if (std::abs(z) <= kSigmaReach) tab.occupied[i] += float(amp * std::exp(-0.5 * z * z));
      tab.empty[i] += float(m.empty_weight * p.probability * normal_cdf((centre - t) / p.sigma));
    }
  }
  double running = 0;
  for (int i = 0; i < n; ++i) {
    running += empty_start[i];
    tab.empty[i] += float(running);
  }
  return tab;
}

void emit(std::vector<CellEvidence>& out, std::size_t cell, double value) {
  if (std::abs(value) > 1e-6) out.push_back({std::uint32_t(cell), float(value)});
}

}  // namespace

std::vector<RayGeometry> ray_geometry(const Rig& rig) {
  if (rig.size() < 2) throw ShapeError("stereo needs a rig of two or more cameras");
  std::vector<RayGeometry> out(rig.size());
  for (std::size_t i = 0; i < rig.size(); ++i) {
    double sum = 0;
    for (std::size_t j = 0; j < rig.size(); ++j)
      if (j != i)
        sum +=
            (rig.cameras[i].T_rig_camera.translation() - rig.cameras[j].T_rig_camera.translation())
                .norm();
    out[i].focal_px = rig.cameras[i].model.fx;
    out[i].baseline_m = sum / double(rig.size() - 1);
  }
  return out;
}

EvidenceRay make_evidence_ray(const RangedFeature& f, const std::vector<double>& probability,
                              const RayGeometry& g, const SensorModel& m) {
  EvidenceRay ray;
  if (probability.size() != f.ranges.size() || probability.empty()) return ray;
  const auto top = std::max_element(probability.begin(), probability.end());
  const std::size_t k_top = std::size_t(top - probability.begin());
  if (!(*top > 0) || *top < m.min_peak_probability || f.ranges[k_top] > m.max_range_m) return ray;
  const double dnorm = f.direction_world.norm();
  if (!(dnorm > 0)) return ray;
  ray.origin_world = f.origin_world;
  ray.direction_world = f.direction_world / dnorm;
  ray.tan_half_angle = m.cone_half_width_px / g.focal_px;
  const double k_sigma = m.range_sigma_px / (g.focal_px * g.baseline_m);
  for (std::size_t k = 0; k < probability.size(); ++k) {
    if (probability[k] < 1e-4 * *top || !(f.ranges[k] > 0)) continue;
    const double r = f.ranges[k];
    ray.peaks.push_back({r, probability[k], std::max(m.range_sigma_min_m, k_sigma * r * r)});
  }
  ray.t_begin = m.min_range_m;
  for (const RangePeak& p : ray.peaks)
    ray.t_end = std::max(ray.t_end, p.range + kSigmaReach * p.sigma);
  return ray;
}

BackboneSample backbone_at(const EvidenceRay& ray, double t, const SensorModel& m) {
  BackboneSample b;
  if (t < ray.t_begin || t > ray.t_end) return b;
  for (const RangePeak& p : ray.peaks) {
    const double z = (t - p.range) / p.sigma;
    if (std::abs(z) <= kSigmaReach)
      b.occupied += m.occupied_weight * p.probability *
                    std::pow(m.range_sigma_min_m / p.sigma, m.occupied_sharpness) *
                    std::exp(-0.5 * z * z);
    b.empty += m.empty_weight * p.probability *
               normal_cdf((p.range - m.empty_margin_sigmas * p.sigma - t) / p.sigma);
  }
  return b;
}

void rasterise_cone_reference(const EvidenceRay& ray, const SensorModel& m, const GridSpec& spec,
                              std::vector<CellEvidence>& out) {
  if (ray.empty()) return;
  const double s = spec.cell_size, reach = lateral_reach(ray, m, s);
  const Vec3 a = ray.origin_world + ray.t_begin * ray.direction_world;
  const Vec3 b = ray.origin_world + ray.t_end * ray.direction_world;
  const CellIndex lo = spec.cell_of(a.cwiseMin(b) - Vec3::Constant(reach));
  const CellIndex hi = spec.cell_of(a.cwiseMax(b) + Vec3::Constant(reach));
  for (int k = std::max(0, lo.z()); k <= std::min(hi.z(), spec.dims.z() - 1); ++k)
    for (int j = std::max(0, lo.y()); j <= std::min(hi.y(), spec.dims.y() - 1); ++j)
      for (int i = std::max(0, lo.x()); i <= std::min(hi.x(), spec.dims.x() - 1); ++i) {
        const CellIndex c(i, j, k);
        const Vec3 v = spec.centre(c) - ray.origin_world;
        const double t = v.dot(ray.direction_world);
        if (t < ray.t_begin || t > ray.t_end) continue;
        const double rho = std::sqrt(std::max(0.0, v.squaredNorm() - t * t));
        emit(out, spec.linear(c), cone_value(ray, m, s, t, rho, backbone_at(ray, t, m)));
      }
}

void rasterise_cone(const EvidenceRay& ray, const SensorModel& m, const GridSpec& spec,
                    std::vector<CellEvidence>& out) {
  if (ray.empty()) return;
  const double s = spec.cell_size, reach = lateral_reach(ray, m, s);
  const BackboneTable tab = tabulate(ray, m, 0.25 * std::min(s, m.range_sigma_min_m));
  const Vec3& o = ray.origin_world;
  const Vec3& d = ray.direction_world;
  int ax = 0;
  d.cwiseAbs().maxCoeff(&ax);
  const int bx = (ax + 1) % 3, cx = (ax + 2) % 3;
  const double ta = ray.t_begin, tb = ray.t_end;
  const double a_lo = std::min(o[ax] + ta * d[ax], o[ax] + tb * d[ax]) - reach;
  const double a_hi = std::max(o[ax] + ta * d[ax], o[ax] + tb * d[ax]) + reach;
  const int s_lo = std::max(0, int(std::floor((a_lo - spec.origin[ax]) / s)));
  const int s_hi = std::min(spec.dims[ax] - 1, int(std::floor((a_hi - spec.origin[ax]) / s)));
  const double side = reach / std::abs(d[ax]);  // bound of the tilted cross-section in a slice
  CellIndex c;
  for (int ia = s_lo; ia <= s_hi; ++ia) {
    c[ax] = ia;
    const double ca = spec.origin[ax] + (ia + 0.5) * s;
    const Vec3 q = o + d * ((ca - o[ax]) / d[ax]);
    const int b0 = std::max(0, int(std::floor((q[bx] - side - spec.origin[bx]) / s)));
    const int b1 =
        std::min(spec.dims[bx] - 1, int(std::floor((q[bx] + side - spec.origin[bx]) / s)));
    const int c0 = std::max(0, int(std::floor((q[cx] - side - spec.origin[cx]) / s)));
    const int c1 =
        std::min(spec.dims[cx] - 1, int(std::floor((q[cx] + side - spec.origin[cx]) / s)));
    for (int ic = c0; ic <= c1; ++ic) {
      c[cx] = ic;
      for (int ib = b0; ib <= b1; ++ib) {
        c[bx] = ib;
        const Vec3 v = spec.centre(c) - o;
        const double t = v.dot(d);
        if (t < ta || t > tb) continue;
        const double rho = std::sqrt(std::max(0.0, v.squaredNorm() - t * t));
        if (rho > reach) continue;
        emit(out, spec.linear(c), cone_value(ray, m, s, t, rho, tab.at(t)));
      }
    }
  }
}

void apply_evidence(DenseGrid<float>& grid, const std::vector<CellEvidence>& evidence,
                    float clamp) {
  float* cells = grid.data();
  for (const CellEvidence& e : evidence)
    cells[e.cell] = std::clamp(cells[e.cell] + e.log_odds, -clamp, clamp);
}

}  // namespace evg::mapper
