// The plain matcher: every window cost from scratch by window_cost(), in double, straight from
// the definition cost = sum over pixels and channels of (a - b - m_c)^2 / samples, m_c the
// clipped difference of the channel means. Tests hold the fast matcher to it.
#include "matcher_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "evg/core/error.hpp"
#include "evg/stereo/matcher.hpp"
#include "matcher_tracks.hpp"

namespace evg::mapper {

RangedFeature match_feature_reference(const MatchView& view, const MatchSetup& setup,
                                      const InterestPoint& ip) {
  if (view.means.size() != view.images.size())
    throw ShapeError("match_feature_reference: the view has no window means (use prepare)");
  RangedFeature f;
  f.camera = view.cameras[ip.slot];
  f.pixel = Vec2(ip.x, ip.y);
  f.origin_world = view.T_world_camera[ip.slot].translation();
  f.direction_world = feature_direction(view, ip.slot, ip.x, ip.y);
  f.ranges = range_hypotheses(view, setup, ip.slot, f.direction_world);
  const std::vector<Track> tracks = feature_tracks(view, ip.slot, f.direction_world);
  const auto offsets = fine_offsets(setup.params.fine_radius_px);
  double best_total = std::numeric_limits<double>::infinity();
  for (std::size_t h = 0; h < f.ranges.size(); ++h) {
    double total = 0;
    for (const Track& t : tracks) {
      const Vec2 nominal = t.pixel(f.ranges[h]);
      Eigen::Vector2i q;
      const MatchImage& img = view.images[t.slot];
      if (!track_centre(nominal, img.width, img.height, setup.margin_px(), &q)) {
        total = std::numeric_limits<double>::infinity();
        continue;
      }
      double best = std::numeric_limits<double>::infinity();
      for (const auto& o : offsets) {
        const Eigen::Vector2i p = q + o;
        const double penalty =
            setup.params.fine_penalty * (p.cast<double>() - nominal).squaredNorm();
        const double cost = window_cost(view, setup, ip.slot, ip.x, ip.y, t.slot, p.x(), p.y());
        best = std::min(best, cost + penalty);
      }
      total += best;
    }
    f.costs.push_back(float(total));
    if (total < best_total) best_total = total, f.best = int(h);
  }
  return f;
}

}  // namespace evg::mapper
