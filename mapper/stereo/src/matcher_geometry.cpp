// Windows, window means, rays, tracks and range hypotheses: what both matchers share.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "evg/core/error.hpp"
#include "evg/stereo/matcher.hpp"
#include "matcher_tracks.hpp"

namespace evg::mapper {
namespace {

constexpr int kMaxHypotheses = 8192;

int disc_count(int r2) {
  int n = 0;
  for (int dy = -20; dy <= 20; ++dy)
    for (int dx = -20; dx <= 20; ++dx) n += dx * dx + dy * dy <= r2;
  return n;
}

MatchWindow round_window(double area_px) {
  int best_r2 = 0, best_count = 1;
  for (int r2 = 1; r2 <= 400; ++r2) {  // ties go to the larger disc
    const int count = disc_count(r2);
    const double diff = std::abs(count - area_px), best_diff = std::abs(best_count - area_px);
    if (diff < best_diff || (diff == best_diff && count > best_count))
      best_r2 = r2, best_count = count;
  }
  MatchWindow w;
  const int r = int(std::floor(std::sqrt(double(best_r2))));
  for (int dy = -r; dy <= r; ++dy) {
    const int half = int(std::floor(std::sqrt(double(best_r2 - dy * dy))));
    w.runs.push_back({dy, -half, 2 * half + 1});
    w.area += 2 * half + 1;
  }
  w.radius = r;
  return w;
}

MatchWindow square_window(double area_px) {
  const int side = std::max(1, int(std::lround(std::sqrt(area_px))));
  MatchWindow w;
  const int lo = -(side / 2);
  for (int dy = lo; dy < lo + side; ++dy) w.runs.push_back({dy, lo, side});
  w.area = side * side;
  w.radius = side / 2;
  return w;
}

Mat3 intrinsics(const CameraModel& m) {
  Mat3 K;
  K << m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1;
  return K;
}

}  // namespace

MatchWindow MatchWindow::make(double area_px, bool round) {
  if (!(area_px >= 1 && area_px <= 1600))
    throw InputError("stereo", 0, "window_area_px", "must be in 1..1600");
  return round ? round_window(area_px) : square_window(area_px);
}

MatchSetup make_match_setup(const StereoParams& params) {
  params.validate();
  return MatchSetup{params, MatchWindow::make(params.window_area_px, params.round_window)};
}

MatchImage window_means(const MatchImage& image, const MatchWindow& window) {
  MatchImage out(image.width, image.height, image.border, image.channels);
  const int padded_w = image.width + 2 * image.border;
  const int rows = image.height + 2 * image.border;
  // Per padded row and channel, prefix sums of the row in double (rows in parallel).
  std::vector<double> prefix(std::size_t(rows) * (padded_w + 1) * 3, 0.0);
  auto P = [&](int row, int x, int c) -> double& {
    return prefix[(std::size_t(row) * (padded_w + 1) + x) * 3 + c];
  };
  tbb::parallel_for(0, rows, [&](int row) {
    const float* px = image.data.data() + std::size_t(row) * image.stride();
    for (int x = 0; x < padded_w; ++x)
      for (int c = 0; c < 3; ++c) P(row, x + 1, c) = P(row, x, c) + px[4 * x + c];
  });
  const double inv_area = 1.0 / window.area;
  tbb::parallel_for(0, image.height, [&](int y) {
    for (int x = 0; x < image.width; ++x) {
      double sum[3] = {0, 0, 0};
      for (const WindowRun& run : window.runs) {
        const int row = y + run.dy + image.border;
        const int x0 = x + run.dx0 + image.border;
        if (row < 0 || row >= rows || x0 < 0 || x0 + run.length > padded_w) continue;
        for (int c = 0; c < 3; ++c) sum[c] += P(row, x0 + run.length, c) - P(row, x0, c);
      }
      float* m = out.at(x, y);
      for (int c = 0; c < 3; ++c) m[c] = float(sum[c] * inv_area);
    }
  });
  return out;
}

double window_cost(const MatchView& view, const MatchSetup& setup, int sa, int ax, int ay, int sb,
                   int bx, int by) {
  const MatchImage& a = view.images[sa];
  const MatchImage& b = view.images[sb];
  const float* ma = view.means[sa].at(ax, ay);
  const float* mb = view.means[sb].at(bx, by);
  const int channels = a.channels;
  const double clip = setup.params.mean_clip;
  double m[3];
  for (int c = 0; c < channels; ++c) m[c] = std::clamp(double(ma[c] - mb[c]), -clip, clip);
  double cost = 0;
  for (const WindowRun& run : setup.window.runs)
    for (int dx = run.dx0; dx < run.dx0 + run.length; ++dx) {
      const float* pa = a.at(ax + dx, ay + run.dy);
      const float* pb = b.at(bx + dx, by + run.dy);
      for (int c = 0; c < channels; ++c) {
        const double d = pa[c] - pb[c] - m[c];
        cost += d * d;
      }
    }
  return cost / (double(setup.window.area) * channels);
}

Vec3 feature_direction(const MatchView& view, int slot, double x, double y) {
  const CameraModel& m = view.models[slot];
  const Vec3 d_camera = Vec3((x - m.cx) / m.fx, (y - m.cy) / m.fy, 1.0).normalized();
  return view.T_world_camera[slot].linear() * d_camera;
}

std::vector<Track> feature_tracks(const MatchView& view, int slot, const Vec3& dir_world) {
  std::vector<Track> tracks;
  const Vec3 origin = view.T_world_camera[slot].translation();
  for (int j = 0; j < int(view.models.size()); ++j) {
    if (j == slot) continue;
    const Mat3 KR = intrinsics(view.models[j]) * view.T_world_camera[j].linear().transpose();
    Track t;
    t.slot = j;
    t.e = KR * (origin - view.T_world_camera[j].translation());
    t.v = KR * dir_world;
    tracks.push_back(t);
  }
  return tracks;
}

std::vector<Eigen::Vector2i> fine_offsets(int radius) {
  std::vector<Eigen::Vector2i> offsets{Eigen::Vector2i(0, 0)};
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      if ((dx || dy) && dx * dx + dy * dy <= radius * radius) offsets.emplace_back(dx, dy);
  return offsets;
}

std::vector<float> range_hypotheses(const MatchView& view, const MatchSetup& setup, int slot,
                                    const Vec3& dir_world) {
  const StereoParams& p = setup.params;
  const std::vector<Track> tracks = feature_tracks(view, slot, dir_world);
  std::vector<float> ranges;
  double r = p.min_range_m;
  while (r <= p.max_range_m && int(ranges.size()) < kMaxHypotheses) {
    bool visible = true;
    double step = std::numeric_limits<double>::infinity();  // fastest other camera
    for (const Track& t : tracks) {
      Eigen::Vector2i centre;
      const MatchImage& img = view.images[t.slot];
      const bool in_front = t.depth(r) > 1e-6;
      visible = visible && in_front &&
                track_centre(t.pixel(r), img.width, img.height, setup.margin_px(), &centre);
      if (in_front) step = std::min(step, t.range_step(r, p.step_px));
    }
    if (visible) ranges.push_back(float(r));
    r += std::isfinite(step) ? std::max(p.voxel_m, step) : p.max_range_m;
  }
  return ranges;
}

}  // namespace evg::mapper
