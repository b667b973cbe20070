#include "evg/evidence/evidence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "evg/core/error.hpp"
#include "evidence_reference.hpp"

namespace evg::mapper {
namespace {

constexpr double kSigmaReach = 4.0;  // a peak's occupied evidence ends this many sigma away

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// The fast kernel's Gaussian and normal CDF: tables over z in [-8, 8], linearly interpolated
// (error below 1e-5), several times cheaper than std::exp and std::erfc.
class NormalTables {
 public:
  NormalTables() {
    for (int i = 0; i <= kSize; ++i) {
      const double z = -kRange + i / kScale;
      gauss_[i] = std::exp(-0.5 * z * z);
      cdf_[i] = normal_cdf(z);
    }
  }
  double gauss(double z) const { return lookup(gauss_, z, 0.0, 0.0); }
  double cdf(double z) const { return lookup(cdf_, z, 0.0, 1.0); }

 private:
  static constexpr int kSize = 4096;
  static constexpr double kRange = 8.0;
  static constexpr double kScale = kSize / (2 * kRange);
  static double lookup(const double* t, double z, double below, double above) {
    const double x = (z + kRange) * kScale;
    if (!(x >= 0)) return below;
    if (x >= kSize) return above;
    const int i = int(x);
    return t[i] + (x - i) * (t[i + 1] - t[i]);
  }
  double gauss_[kSize + 1];
  double cdf_[kSize + 1];
};

const NormalTables& normal_tables() {
  static const NormalTables tables;
  return tables;
}

// A peak's occupied amplitude and empty weight: both fall with its range uncertainty.
double occupied_amplitude(const SensorModel& m, const RangePeak& p) {
  return m.occupied_weight * p.probability *
         std::pow(m.range_sigma_min_m / p.sigma, m.occupied_sharpness);
}
double empty_amplitude(const SensorModel& m, const RangePeak& p) {
  return m.empty_weight * p.probability *
         std::pow(m.range_sigma_min_m / p.sigma, m.empty_sharpness);
}

double half_width(double min_cells, double cell, double tan_half_angle, double t, double scale) {
  return std::max(min_cells * cell, scale * t * tan_half_angle);
}

// The farthest any part of the cone reaches sideways from its axis [m].
double lateral_reach(const EvidenceRay& ray, const SensorModel& m, double cell) {
  const double scale = std::max(1.0, m.occupied_lateral_scale);
  const double min_cells = std::max(m.min_half_width_cells, m.empty_min_half_width_cells);
  return half_width(min_cells, cell, ray.tan_half_angle, ray.t_end, scale) +
         m.lateral_edge_cells * cell;
}

// Cell value from the backbone components at t and the distance rho from the axis.
double cone_value(const EvidenceRay& ray, const SensorModel& m, double cell, double t, double rho,
                  const BackboneSample& b) {
  const double edge = m.lateral_edge_cells * cell;
  const double w_occ =
      half_width(m.min_half_width_cells, cell, ray.tan_half_angle, t, m.occupied_lateral_scale);
  const double w_emp = half_width(m.empty_min_half_width_cells, cell, ray.tan_half_angle, t, 1.0);
  const double empty = t > ray.empty_end ? 0.0 : b.empty;
  return b.occupied * lateral_weight(rho, w_occ, edge) - empty * lateral_weight(rho, w_emp, edge);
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
  const NormalTables& nt = normal_tables();
  for (const RangePeak& p : ray.peaks) {
    const double amp = occupied_amplitude(m, p), emp = empty_amplitude(m, p);
    const double centre = p.range - m.empty_margin_sigmas * p.sigma;
    const double lo = std::min(p.range, centre) - 6.0 * p.sigma;
    const double hi = std::max(p.range + kSigmaReach * p.sigma, centre + 6.0 * p.sigma);
    const int i_lo = std::clamp(int(std::floor((lo - tab.t0) / step)), 0, n);
    const int i_hi = std::clamp(int(std::ceil((hi - tab.t0) / step)) + 1, 0, n);
    empty_start[0] += emp;
    empty_start[i_lo] -= emp;
    for (int i = i_lo; i < i_hi; ++i) {
      const double t = tab.t0 + i * step;
      const double z = (t - p.range) / p.sigma;
      if (std::abs(z) <= kSigmaReach) tab.occupied[i] += float(amp * nt.gauss(z));
      tab.empty[i] += float(emp * nt.cdf((centre - t) / p.sigma));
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

// Where the cone meets the grid, slice by slice along the ray's major axis `ax`: for each
// slice (fixed ax index) the rows (cx index) it touches, and in each row the exact interval of
// cells (bx index) whose centres lie within the cone's lateral reach of the axis.
struct ConeSlicer {
  int ax = 0, bx = 1, cx = 2;
  int slice_lo = 0, slice_hi = -1;
  double reach2 = 0, side = 0;
  double inv_cell = 1, inv_two_qa = 0;  // reciprocals: the loops multiply
  const EvidenceRay& ray;
  const GridSpec& spec;

  ConeSlicer(const EvidenceRay& r, const SensorModel& m, const GridSpec& g) : ray(r), spec(g) {
    const Vec3& o = ray.origin_world;
    const Vec3& d = ray.direction_world;
    d.cwiseAbs().maxCoeff(&ax);
    bx = (ax + 1) % 3;
    cx = (ax + 2) % 3;
    const double s = spec.cell_size, reach = lateral_reach(ray, m, s);
    reach2 = reach * reach;
    side = reach / std::abs(d[ax]);  // bound of the tilted cross-section within a slice
    inv_cell = 1.0 / s;
    const double qa = 1.0 - d[bx] * d[bx];
    inv_two_qa = qa < 1e-12 ? 0.0 : 1.0 / (2 * qa);
    const double a0 = o[ax] + ray.t_begin * d[ax], a1 = o[ax] + ray.t_end * d[ax];
    slice_lo = std::max(0, int(std::floor((std::min(a0, a1) - reach - spec.origin[ax]) / s)));
    slice_hi = std::min(spec.dims[ax] - 1,
                        int(std::floor((std::max(a0, a1) + reach - spec.origin[ax]) / s)));
  }
  // Index interval [lo, hi] of cells along `axis` whose centres offset from the ray origin lie
  // in [x0, x1], clipped to the grid; false if empty.
  bool cells_between(int axis, double x0, double x1, int& lo, int& hi) const {
    const double base = spec.origin[axis] - ray.origin_world[axis];
    lo = std::max(0, int(std::ceil((x0 - base) * inv_cell - 0.5)));
    hi = std::min(spec.dims[axis] - 1, int(std::floor((x1 - base) * inv_cell - 0.5)));
    return lo <= hi;
  }
  // Rows of slice va (offset of the slice's cell centres from the origin along ax).
  bool row_range(double va, int& lo, int& hi) const {
    const Vec3& d = ray.direction_world;
    const double qc = va / d[ax] * d[cx];
    return cells_between(cx, qc - side, qc + side, lo, hi);
  }
  // Cells of a row: rho^2(vb) = |v|^2 - (v.d)^2 <= reach^2 is a quadratic in vb.
  bool cell_range(double va, double vc, int& lo, int& hi) const {
    const Vec3& d = ray.direction_world;
    const double qa = 1.0 - d[bx] * d[bx];
    const double tr = va * d[ax] + vc * d[cx];  // v.d without the bx term
    const double qb = -2.0 * tr * d[bx];
    const double qc = va * va + vc * vc - tr * tr - reach2;
    if (qa < 1e-12) return false;  // the ray runs along bx: cannot happen, bx is not major
    const double disc = qb * qb - 4 * qa * qc;
    if (disc < 0) return false;
    const double root = std::sqrt(disc);
    return cells_between(bx, (-qb - root) * inv_two_qa, (-qb + root) * inv_two_qa, lo, hi);
  }
};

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

double uniqueness(const RangedFeature& f) {
  if (f.best < 0 || std::size_t(f.best) >= f.costs.size()) return 0.0;
  const double second = runner_up_cost(f, int(kPeakHalfWidth));
  const double c1 = std::max(0.0, double(f.costs[std::size_t(f.best)]));
  if (!std::isfinite(second)) return std::numeric_limits<double>::infinity();
  return c1 > 0 ? second / c1 - 1.0 : std::numeric_limits<double>::infinity();
}

EvidenceRay make_evidence_ray(const RangedFeature& f, const std::vector<double>& probability,
                              const RayGeometry& g, const SensorModel& m) {
  EvidenceRay ray;
  if (probability.size() != f.ranges.size() || probability.empty()) return ray;
  const auto top = std::max_element(probability.begin(), probability.end());
  const std::size_t k_top = std::size_t(top - probability.begin());
  if (!(*top > 0) || *top < m.min_peak_probability || f.ranges[k_top] > m.max_range_m) return ray;
  if (m.min_uniqueness > 0 && uniqueness(f) < m.min_uniqueness) return ray;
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
    if (std::abs(z) <= kSigmaReach) b.occupied += occupied_amplitude(m, p) * std::exp(-0.5 * z * z);
    b.empty += empty_amplitude(m, p) *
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

// Also built for x86-64-v2 (SSE4.1 rounding for the floor/ceil of every row and cell range; no
// FMA, so both builds give the same values bit for bit), chosen at load time. Not under
// ThreadSanitizer: it instruments the clones' resolver, which the loader runs before TSan's
// runtime has started (the test binaries crashed before main).
#if defined(__SANITIZE_THREAD__)
#define EVG_ALSO_FOR_X86_64_V2
#else
#define EVG_ALSO_FOR_X86_64_V2 __attribute__((target_clones("arch=x86-64-v2", "default")))
#endif
EVG_ALSO_FOR_X86_64_V2 void rasterise_cone(const EvidenceRay& ray, const SensorModel& m,
                                           const GridSpec& spec, std::vector<CellEvidence>& out) {
  if (ray.empty()) return;
  const double s = spec.cell_size;
  const ConeSlicer slicer(ray, m, spec);
  // A fifth of the sharpest peak's sigma keeps the interpolation error below 1% of a peak.
  double sharpest = ray.peaks.front().sigma;
  for (const RangePeak& p : ray.peaks) sharpest = std::min(sharpest, p.sigma);
  const BackboneTable tab = tabulate(ray, m, 0.2 * sharpest);
  // tab.at() with the division by the step hoisted out of the loop.
  const double inv_step = 1.0 / tab.step;
  const int last = int(tab.occupied.size()) - 2;
  const float* occupied = tab.occupied.data();
  const float* empty = tab.empty.data();
  const auto backbone = [&](double t) {
    const double x = (t - tab.t0) * inv_step;
    const int i = std::clamp(int(x), 0, last);
    const double f = std::clamp(x - i, 0.0, 1.0);
    return BackboneSample{occupied[i] + f * (occupied[i + 1] - occupied[i]),
                          empty[i] + f * (empty[i + 1] - empty[i])};
  };
  const int ax = slicer.ax, bx = slicer.bx, cx = slicer.cx;
  const std::size_t stride[3] = {1, std::size_t(spec.dims.x()),
                                 std::size_t(spec.dims.x()) * spec.dims.y()};
  const Vec3& d = ray.direction_world;
  for (int ia = slicer.slice_lo; ia <= slicer.slice_hi; ++ia) {
    int c0, c1;
    const double va = spec.origin[ax] + (ia + 0.5) * s - ray.origin_world[ax];
    if (!slicer.row_range(va, c0, c1)) continue;
    for (int ic = c0; ic <= c1; ++ic) {
      const double vc = spec.origin[cx] + (ic + 0.5) * s - ray.origin_world[cx];
      int b0, b1;
      if (!slicer.cell_range(va, vc, b0, b1)) continue;
      const std::size_t base = ia * stride[ax] + ic * stride[cx];
      for (int ib = b0; ib <= b1; ++ib) {
        const double vb = spec.origin[bx] + (ib + 0.5) * s - ray.origin_world[bx];
        const double t = va * d[ax] + vb * d[bx] + vc * d[cx];
        if (t < ray.t_begin || t > ray.t_end) continue;
        const double rho2 = va * va + vb * vb + vc * vc - t * t;
        const double rho = rho2 > 0 ? std::sqrt(rho2) : 0.0;
        emit(out, base + ib * stride[bx], cone_value(ray, m, s, t, rho, backbone(t)));
      }
    }
  }
}

void apply_evidence(DenseGrid<float>& grid, const std::vector<CellEvidence>& evidence, float clamp,
                    DenseGrid<std::uint8_t>* support) {
  float* cells = grid.data();
  std::uint8_t* steps = support ? support->data() : nullptr;
  for (const CellEvidence& e : evidence) {
    cells[e.cell] = std::clamp(cells[e.cell] + e.log_odds, -clamp, clamp);
    if (steps && e.log_odds > 0) {
      const long add = std::lround(double(e.log_odds) * kSupportSteps);
      steps[e.cell] = std::uint8_t(std::min<long>(255, steps[e.cell] + add));
    }
  }
}

std::size_t keep_contested_cells(DenseGrid<float>& grid, const DenseGrid<std::uint8_t>& support,
                                 double min_support) {
  if (support.spec() != grid.spec())
    throw ShapeError("support grid differs from the evidence grid");
  const long need = std::max(1L, std::lround(min_support * kSupportSteps));
  std::size_t raised = 0;
  float* cells = grid.data();
  const std::uint8_t* steps = support.data();
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (steps[i] >= need && cells[i] < 0) {
      cells[i] = 0;
      ++raised;
    }
  return raised;
}

}  // namespace evg::mapper
