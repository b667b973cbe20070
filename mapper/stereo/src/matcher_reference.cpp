// The plain matcher: every window cost from scratch, in double, straight from the definition
// cost = sum over pixels and channels of (a - b - m_c)^2 / samples, m_c the clipped difference
// of the channel means. Tests hold the fast matcher to it.
#include <algorithm>
#include <cmath>
#include <limits>

#include "evg/stereo/matcher.hpp"
#include "matcher_reference.hpp"
#include "matcher_tracks.hpp"

namespace evg::mapper {
namespace {

std::vector<Eigen::Vector2i> window_pixels(const MatchWindow& w) {
  std::vector<Eigen::Vector2i> px;
  for (const WindowRun& r : w.runs)
    for (int dx = r.dx0; dx < r.dx0 + r.length; ++dx) px.emplace_back(dx, r.dy);
  return px;
}

double window_cost(const MatchView& view, const MatchSetup& setup, const InterestPoint& ip, int j,
                   const Eigen::Vector2i& t) {
  const auto pixels = window_pixels(setup.window);
  const MatchImage& a_img = view.images[ip.slot];
  const MatchImage& b_img = view.images[j];
  const int channels = a_img.channels;
  double cost = 0;
  for (int c = 0; c < channels; ++c) {
    double mean_a = 0, mean_b = 0;
    for (const auto& o : pixels) {
      mean_a += a_img.at(ip.x + o.x(), ip.y + o.y())[c];
      mean_b += b_img.at(t.x() + o.x(), t.y() + o.y())[c];
    }
    const double n = double(pixels.size());
    const double clip = setup.params.mean_clip;
    const double m = std::clamp((mean_a - mean_b) / n, -clip, clip);
    for (const auto& o : pixels) {
      const double d =
          a_img.at(ip.x + o.x(), ip.y + o.y())[c] - b_img.at(t.x() + o.x(), t.y() + o.y())[c] - m;
      cost += d * d;
    }
  }
  return cost / (double(pixels.size()) * channels);
}

}  // namespace

RangedFeature match_feature_reference(const MatchView& view, const MatchSetup& setup,
                                      const InterestPoint& ip) {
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
        best = std::min(best, window_cost(view, setup, ip, t.slot, p) + penalty);
      }
      total += best;
    }
    f.costs.push_back(float(total));
    if (total < best_total) best_total = total, f.best = int(h);
  }
  return f;
}

}  // namespace evg::mapper
