#include "pick_views.hpp"

#include <algorithm>

#include "evg/core/error.hpp"

namespace evg::mapper::detail {

std::vector<std::size_t> pick_views(const io::Dataset& dataset, int count, bool need_plain,
                                    bool stagger) {
  std::vector<std::size_t> ground;
  for (std::size_t i = 0; i < dataset.views.size(); ++i) {
    const io::ViewRecord& v = dataset.views[i];
    if (v.kind == io::ViewKind::kGround && !v.textured.empty() &&
        (!need_plain || v.plain.size() == dataset.rig.size()))
      ground.push_back(i);
  }
  if (ground.empty())
    throw InputError(dataset.path("dataset.json"), 0, "views",
                     need_plain ? "no ground view with textured and plain images to calibrate from"
                                : "no ground view with textured images to calibrate from");
  std::vector<std::size_t> out;
  const std::size_t n = std::min<std::size_t>(ground.size(), std::size_t(std::max(count, 0)));
  const std::size_t share = n > 0 ? ground.size() / n : 1;
  for (std::size_t k = 0; k < n; ++k)
    out.push_back(stagger ? ground[k * ground.size() / n + k % share]
                          : ground[(2 * k + 1) * ground.size() / (2 * n)]);
  return out;
}

}  // namespace evg::mapper::detail
