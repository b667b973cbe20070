// JSON and terminal forms of a RangeScore.
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/metrics/range_score.hpp"

namespace evg::metrics {
namespace {

nlohmann::json counts_json(const RangeCounts& c, const RangeScoreParams& p) {
  nlohmann::json j;
  j["features"] = c.features;
  j["correct"] = c.correct;
  j["unranged"] = c.unranged;
  j["correct_fraction"] = c.correct_fraction();
  nlohmann::json m, px;
  for (std::size_t i = 0; i < p.percentiles.size(); ++i) {
    char key[16];
    std::snprintf(key, sizeof key, "p%g", p.percentiles[i]);
    m[key] = c.error_m_percentiles.at(i);
    px[key] = c.error_px_percentiles.at(i);
  }
  j["error_m"] = m;
  j["error_px"] = px;
  return j;
}

}  // namespace

std::string range_score_to_json(const RangeScore& s) {
  nlohmann::json j = counts_json(s.overall, s.params);
  j["format"] = "evgrid-range-score";
  j["schema_version"] = 1;
  j["tolerance_px"] = s.params.tolerance_px;
  j["views"] = s.views;
  j["no_truth"] = s.no_truth;
  j["outside_search"] = s.outside_search;
  j["correct_fraction_with_outside"] = s.correct_fraction_with_outside();
  for (const auto& [name, c] : s.by_material) j["by_material"][name] = counts_json(c, s.params);
  for (const auto& [name, c] : s.by_camera) j["by_camera"][name] = counts_json(c, s.params);
  j["by_view"] = nlohmann::json::object();
  for (const auto& [id, f] : s.by_view) j["by_view"][id] = f;
  return j.dump(2) + "\n";
}

void write_range_score_json(const std::string& path, const RangeScore& score) {
  const std::string text = range_score_to_json(score);
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw IoError(tmp, "write failed");
  });
}

std::string format_range_score(const RangeScore& s) {
  std::string out;
  char line[200];
  auto row = [&](const std::string& name, const RangeCounts& c) {
    std::snprintf(line, sizeof line, "%-18s %9zu %8.1f%%   %8.3f %8.3f   %6.2f %6.2f\n",
                  name.c_str(), c.features, 100.0 * c.correct_fraction(),
                  c.error_m_percentiles.empty() ? 0.0 : c.error_m_percentiles.front(),
                  c.error_m_percentiles.size() > 1 ? c.error_m_percentiles[1] : 0.0,
                  c.error_px_percentiles.empty() ? 0.0 : c.error_px_percentiles.front(),
                  c.error_px_percentiles.size() > 1 ? c.error_px_percentiles[1] : 0.0);
    out += line;
  };
  std::snprintf(line, sizeof line,
                "ranges of %zu views; correct = within %.2g px of disparity\n%-18s %9s %9s   "
                "%8s %8s   %6s %6s\n",
                s.views, s.params.tolerance_px, "", "features", "correct", "err m", "(2nd p)",
                "err px", "(2nd p)");
  out += line;
  row("overall", s.overall);
  for (const auto& [name, c] : s.by_material) row("  " + name, c);
  for (const auto& [name, c] : s.by_camera) row("  " + name, c);
  std::snprintf(line, sizeof line,
                "left out: %zu features that saw nothing, %zu whose surface lies outside the\n"
                "searched ranges (overall with those counted wrong: %.1f%%)\n",
                s.no_truth, s.outside_search, 100.0 * s.correct_fraction_with_outside());
  out += line;
  return out;
}

}  // namespace evg::metrics
