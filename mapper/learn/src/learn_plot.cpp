// A tiny plotter for the learning curve: each evaluation's score as a grey dot and the best
// score so far as a red line, on a white canvas with a frame and ten ticks per axis.
#include <algorithm>
#include <cmath>

#include "evg/core/image.hpp"
#include "evg/learn/learn.hpp"

namespace evg::mapper {
namespace {

struct Canvas {
  ImageU8 img;
  void dot(int x, int y, Rgb8 c, int r = 1) {
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) set(x + dx, y + dy, c);
  }
  void set(int x, int y, Rgb8 c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    for (int ch = 0; ch < 3; ++ch) img.at(x, y, ch) = c[ch];
  }
  void line(int x0, int y0, int x1, int y1, Rgb8 c) {  // Bresenham
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
    const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    for (int err = dx + dy;;) {
      dot(x0, y0, c, 0);
      if (x0 == x1 && y0 == y1) break;
      const int e2 = 2 * err;
      if (e2 >= dy) err += dy, x0 += sx;
      if (e2 <= dx) err += dx, y0 += sy;
    }
  }
};

}  // namespace

ImageU8 plot_learning_curve(const std::vector<LearnEvaluation>& history, int width, int height) {
  Canvas cv{ImageU8(std::max(width, 64), std::max(height, 48), 3, 255)};
  const int left = 40, right = cv.img.width - 10, top = 10, bottom = cv.img.height - 30;
  const Rgb8 black{0, 0, 0}, grey{120, 120, 120}, red{220, 30, 30};
  cv.line(left, bottom, right, bottom, black);
  cv.line(left, top, left, bottom, black);
  for (int t = 0; t <= 10; ++t) {
    const int x = left + (right - left) * t / 10, y = bottom - (bottom - top) * t / 10;
    cv.line(x, bottom, x, bottom + 4, black);
    cv.line(left - 4, y, left, y, black);
  }
  if (history.empty()) return cv.img;
  double lo = history[0].criterion.score, hi = lo;
  for (const auto& e : history) {
    lo = std::min(lo, e.criterion.score);
    hi = std::max(hi, e.criterion.score);
  }
  if (hi - lo < 1e-12) hi = lo + 1.0;
  const auto px = [&](std::size_t i) {
    return left + int(std::lround(double(right - left) * double(i) /
                                  double(std::max<std::size_t>(history.size() - 1, 1))));
  };
  const auto py = [&](double s) {
    return bottom - int(std::lround((s - lo) / (hi - lo) * (bottom - top)));
  };
  double best = history[0].criterion.score;
  for (std::size_t i = 0; i < history.size(); ++i) {
    const double s = history[i].criterion.score;
    cv.dot(px(i), py(s), grey, 1);
    const double next_best = std::min(best, s);
    if (i > 0) cv.line(px(i - 1), py(best), px(i), py(next_best), red);
    best = next_best;
  }
  return cv.img;
}

}  // namespace evg::mapper
