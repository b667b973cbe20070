// The coloured grid and the standpoints views are rendered from.
#include "evg/views/views.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "evg/core/error.hpp"

namespace evg::mapper {
namespace {

/// Mean ground-view position per traverse stop, in stop order.
std::vector<Vec3> stop_positions(const io::Dataset& dataset) {
  std::map<int, std::pair<Vec3, int>> sums;
  for (const io::ViewRecord& v : dataset.views) {
    if (v.kind != io::ViewKind::kGround) continue;
    auto& s = sums.try_emplace(v.stop, Vec3::Zero(), 0).first->second;
    s.first += v.T_world_rig.translation();
    ++s.second;
  }
  std::vector<Vec3> stops;
  for (const auto& [stop, s] : sums) stops.push_back(s.first / s.second);
  return stops;
}

}  // namespace

ColouredGrid::ColouredGrid(const DenseGrid<float>& log_odds, const io::SparseColours& colours,
                           float opaque_above)
    : grid_(log_odds), colours_(colours), opaque_above_(opaque_above) {
  if (colours.spec != log_odds.spec())
    throw ShapeError("the colours belong to a grid of another shape or placement");
  if (colours.rgb.size() != colours.cells.size())
    throw ShapeError("colours: " + std::to_string(colours.rgb.size()) + " colours for " +
                     std::to_string(colours.cells.size()) + " cells");
}

std::optional<Rgb8> ColouredGrid::colour(std::size_t linear) const {
  const auto it = std::lower_bound(colours_.cells.begin(), colours_.cells.end(), linear);
  if (it == colours_.cells.end() || *it != linear) return std::nullopt;
  return colours_.rgb[std::size_t(it - colours_.cells.begin())];
}

void ViewHeights::validate() const {
  const std::pair<const char*, double> all[] = {
      {"mouse_m", mouse_m}, {"knee_m", knee_m}, {"eye_m", eye_m}};
  for (const auto& [key, h] : all)
    if (!(h >= 0 && h < 100)) throw InputError("", 0, key, "height must be in [0, 100) m");
}

Standpoint parse_standpoint(const std::string& text, const std::string& key) {
  std::stringstream ss(text);
  std::vector<double> v;
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("", 0, key, "'" + text + "': '" + item + "' is not a number");
    }
  }
  if (v.size() != 4 || !std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }))
    throw InputError("", 0, key, "'" + text + "': expected x,y,z,yaw (metres, degrees)");
  return {Vec3(v[0], v[1], v[2]), v[3] * kPi / 180.0};
}

std::vector<Standpoint> traverse_standpoints(const io::Dataset& dataset, double height_m,
                                             int between) {
  const std::vector<Vec3> stops = stop_positions(dataset);
  if (stops.empty())
    throw InputError(dataset.path("dataset.json"), 0, "views", "no ground views to traverse");
  if (between < 0) throw InputError("", 0, "between", "must be >= 0");
  const double frames = double(stops.size() - 1) * (double(between) + 1) + 1;
  if (frames > double(kMaxRunthroughFrames))
    throw InputError(
        "", 0, "between",
        std::to_string(between) + " frames between each of " + std::to_string(stops.size()) +
            " stops make " + std::to_string(std::llround(frames)) +
            " frames per height, over the " + std::to_string(kMaxRunthroughFrames) +
            " a runthrough may have (at most " +
            std::to_string((kMaxRunthroughFrames - 1) / std::max<std::size_t>(1, stops.size() - 1) -
                           1) +
            " between)");
  std::vector<Standpoint> out;
  for (std::size_t s = 0; s < stops.size(); ++s) {
    const Vec3 next = s + 1 < stops.size() ? stops[s + 1] : stops[s];
    const Vec3 prev = s > 0 ? stops[s - 1] : stops[s];
    const Vec3 travel = (s + 1 < stops.size() ? next - stops[s] : stops[s] - prev);
    const double yaw = travel.head<2>().norm() > 1e-9 ? std::atan2(travel.y(), travel.x()) : 0.0;
    const int steps = s + 1 < stops.size() ? between + 1 : 1;
    for (int k = 0; k < steps; ++k) {
      Vec3 p = stops[s] + (next - stops[s]) * (double(k) / (between + 1));
      p.z() = dataset.floor_z + height_m;
      out.push_back({p, yaw});
    }
  }
  return out;
}

}  // namespace evg::mapper
