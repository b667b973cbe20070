// The stereo hits of a set of views, and the map of where they lie.
#include "evg/map/stereo_hits.hpp"

#include <cmath>

#include "evg/evidence/evidence.hpp"

namespace evg::mapper {

std::vector<Vec3> stereo_hits(const std::vector<ViewRanges>& views, const GridSpec& spec,
                              const SensorModel& model) {
  std::vector<Vec3> out;
  const Vec3 top = spec.max_corner();
  for (const ViewRanges& v : views)
    for (const RangedFeature& f : v.features) {
      if (f.best < 0) continue;
      const double r = f.best_range();
      if (!(r >= model.min_range_m && r <= model.max_range_m)) continue;
      if (model.min_uniqueness > 0 && uniqueness(f) < model.min_uniqueness) continue;
      const double n = f.direction_world.norm();
      if (!(n > 0)) continue;
      const Vec3 p = f.origin_world + f.direction_world * (r / n);
      if ((p.array() >= spec.origin.array()).all() && (p.array() < top.array()).all())
        out.push_back(p);
    }
  return out;
}

DenseGrid<float> hit_map(const GridSpec& spec, const std::vector<Vec3>& hits) {
  spec.validate("hit map");
  DenseGrid<float> sum(spec, 0.0f);
  for (const Vec3& p : hits) {
    const Vec3 u = (p - spec.origin) / spec.cell_size - Vec3::Constant(0.5);
    const Vec3 base = u.array().floor();
    const Vec3 w = u - base;  // weight of the upper neighbour along each axis
    for (int corner = 0; corner < 8; ++corner) {
      CellIndex c;
      double weight = 1;
      for (int a = 0; a < 3; ++a) {
        const int up = (corner >> a) & 1;
        c[a] = int(base[a]) + up;
        weight *= up ? w[a] : 1 - w[a];
      }
      if (spec.contains(c)) sum.at(c) += float(weight);
    }
  }
  for (float& v : sum.values()) v = std::log1p(v);
  return sum;
}

PartialSamples prepare_hit_samples(const std::vector<Vec3>& hits, const GridSpec& spec,
                                   const RegisterParams& params) {
  if (params.residual != Residual::kMatchPartial) return prepare_point_samples(hits, spec, params);
  const DenseGrid<float> own = hit_map(spec, hits);
  return prepare_point_samples(hits, spec, params, &own);
}

}  // namespace evg::mapper
