#include "distance_histogram.hpp"

#include <algorithm>
#include <cmath>

#include "evg/metrics/distance_transform.hpp"

namespace evg::metrics::detail {

void SquaredDistanceHistogram::add(float sq) {
  ++count_;
  if (sq == kNoFeature) {
    ++unreachable_;
    return;
  }
  const auto v = std::uint32_t(sq);
  if (v >= kDenseBins) {
    overflow_.push_back(v);
    return;
  }
  // Grown to the largest value seen: a layer near walls needs a few bins, not 64 Ki.
  if (v >= dense_.size())
    dense_.resize(std::min<std::size_t>(kDenseBins, 2 * std::size_t(v) + 16), 0);
  ++dense_[v];
}

void SquaredDistanceHistogram::merge(SquaredDistanceHistogram&& o) {
  count_ += o.count_;
  unreachable_ += o.unreachable_;
  overflow_.insert(overflow_.end(), o.overflow_.begin(), o.overflow_.end());
  if (o.dense_.size() > dense_.size()) std::swap(dense_, o.dense_);
  for (std::size_t v = 0; v < o.dense_.size(); ++v) dense_[v] += o.dense_[v];
}

DistanceStats SquaredDistanceHistogram::stats(double cell_size_m) {
  DistanceStats s;
  s.count = count_;
  if (count_ == 0 || unreachable_ > 0) return s;
  std::sort(overflow_.begin(), overflow_.end());
  // Nearest rank: the value at 1-based rank ceil(p n).
  const auto rank_of = [&](double p) {
    return std::max<std::uint64_t>(1, std::uint64_t(std::ceil(p * double(count_))));
  };
  const std::uint64_t median_rank = rank_of(0.5), p95_rank = rank_of(0.95);
  double sum = 0;
  std::uint64_t seen = 0;
  const auto visit = [&](std::uint32_t v, std::uint64_t n) {
    const double d = std::sqrt(double(v)) * cell_size_m;
    sum += d * double(n);
    if (seen < median_rank && seen + n >= median_rank) s.median_m = d;
    if (seen < p95_rank && seen + n >= p95_rank) s.p95_m = d;
    seen += n;
    s.max_m = d;
  };
  for (std::size_t v = 0; v < dense_.size(); ++v)
    if (dense_[v]) visit(std::uint32_t(v), dense_[v]);
  for (std::uint32_t v : overflow_) visit(v, 1);
  s.mean_m = sum / double(count_);
  return s;
}

}  // namespace evg::metrics::detail
