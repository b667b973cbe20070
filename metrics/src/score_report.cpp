#include "evg/metrics/score_report.hpp"

#include <cstdio>
#include <sstream>

namespace evg::metrics {
namespace {

std::string number(const std::optional<double>& v, const char* format = "%.4f") {
  if (!v) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, *v);
  return text;
}

std::string distances(const DistanceStats& d) {
  return number(d.mean_m) + "/" + number(d.median_m) + "/" + number(d.p95_m);
}

std::string range_of(const BandScore& b) {
  if (!b.band) return "any";
  char text[48];
  std::snprintf(text, sizeof text, "%.2f-%.2f", b.band->min_height_m, b.band->max_height_m);
  return text;
}

void ratio_table(std::ostringstream& o, const GridScore& s) {
  char line[512];
  std::snprintf(line, sizeof line, "%-8s %-10s %7s %7s %7s %7s %7s %7s %7s %7s %7s  %-22s %-22s\n",
                "band", "height[m]", "occ_P", "occ_R", "occ_F1", "F1tol1", "occ_IoU", "emp_P",
                "emp_R", "unknown", "f_free", "accuracy mean/med/p95", "completeness m/m/p95");
  o << line;
  for (const BandScore& b : s.bands) {
    const CellCounts& c = b.counts;
    std::snprintf(line, sizeof line,
                  "%-8s %-10s %7s %7s %7s %7s %7s %7s %7s %7s %7s  %-22s %-22s\n", b.name.c_str(),
                  range_of(b).c_str(), number(occupied_precision(c)).c_str(),
                  number(occupied_recall(c)).c_str(), number(occupied_f1(c)).c_str(),
                  number(occupied_f1_tol1(c)).c_str(), number(occupied_iou(c)).c_str(),
                  number(empty_precision(c)).c_str(), number(empty_recall(c)).c_str(),
                  number(unknown_fraction(c)).c_str(), number(false_free_rate(c)).c_str(),
                  distances(b.accuracy).c_str(), distances(b.completeness).c_str());
    o << line;
  }
}

void count_table(std::ostringstream& o, const GridScore& s) {
  char line[512];
  std::snprintf(line, sizeof line, "\n%-8s %11s %10s %10s %10s %10s %10s %11s %10s %10s\n",
                "counts", "observed", "true_occ", "missed", "false_free", "false_occ", "unk_free",
                "true_empty", "pred_near", "true_near");
  o << line;
  for (const BandScore& b : s.bands) {
    const CellCounts& c = b.counts;
    std::snprintf(
        line, sizeof line, "%-8s %11llu %10llu %10llu %10llu %10llu %10llu %11llu %10llu %10llu\n",
        b.name.c_str(), (unsigned long long)c.observed(),
        (unsigned long long)c.occupied_called_occupied,
        (unsigned long long)c.occupied_called_unknown, (unsigned long long)c.occupied_called_empty,
        (unsigned long long)c.free_called_occupied, (unsigned long long)c.free_called_unknown,
        (unsigned long long)c.free_called_empty, (unsigned long long)c.predicted_near_true,
        (unsigned long long)c.true_near_predicted);
    o << line;
  }
}

void colour_line(std::ostringstream& o, const ColourScore& c) {
  o << "\ncolour error over " << c.compared << " correctly occupied cells [grey levels]: ";
  if (!c.mean_abs) {
    o << "-";
  } else {
    o << "mean abs " << number(c.mean_abs, "%.2f") << " (r " << number((*c.mean_abs_rgb)[0], "%.2f")
      << " g " << number((*c.mean_abs_rgb)[1], "%.2f") << " b "
      << number((*c.mean_abs_rgb)[2], "%.2f") << "), rms " << number(c.rms, "%.2f") << " (r "
      << number((*c.rms_rgb)[0], "%.2f") << " g " << number((*c.rms_rgb)[1], "%.2f") << " b "
      << number((*c.rms_rgb)[2], "%.2f") << ")";
  }
  o << "; " << c.without_colour << " without a grid colour, " << c.without_albedo
    << " without a true albedo\n";
}

void traversable_lines(std::ostringstream& o, const TraversableScore& t) {
  char line[512];
  std::snprintf(line, sizeof line,
                "\ntraversable floor for a robot %.3f m tall (from %.3f m), %.3f m in radius "
                "[m^2]:\n",
                t.robot.height_m, t.robot.clearance_m, t.robot.radius_m);
  o << line;
  std::snprintf(line, sizeof line,
                "  truly %.4f, called and truly %.4f, truly but not called %.4f, recall %s\n"
                "  FALSE TRAVERSABLE %.4f (called, an obstacle truly in the footprint); called "
                "%.4f; seen %.4f\n",
                t.area_m2(t.truly_traversable), t.area_m2(t.traversable_called),
                t.area_m2(t.traversable_missed), number(t.recall()).c_str(),
                t.area_m2(t.false_traversable), t.area_m2(t.called_traversable), t.area_m2(t.seen));
  o << line;
}

std::string change_line(const MetricComparison& m) {
  std::ostringstream o;
  o << "  " << (m.band.empty() ? std::string() : m.band + " ") << m.metric << ": "
    << number(m.baseline, "%.6g") << " -> " << number(m.current, "%.6g");
  if (m.baseline && m.current) {
    char delta[48];
    std::snprintf(delta, sizeof delta, " (%+.6g, tolerance %.6g)", *m.current - *m.baseline,
                  m.tolerance);
    o << delta;
  }
  if (!m.note.empty()) o << " [" << m.note << "]";
  return o.str() + "\n";
}

}  // namespace

std::string format_score_table(const GridScore& s) {
  std::ostringstream o;
  o << "score of " << s.grid_path << " against " << s.dataset_dir << ": " << s.cells
    << " cells, thresholds " << s.thresholds.occupied << " / " << s.thresholds.empty
    << ", distances in m\n";
  ratio_table(o, s);
  count_table(o, s);
  if (s.colour) colour_line(o, *s.colour);
  if (s.traversable) traversable_lines(o, *s.traversable);
  return o.str();
}

std::string format_baseline_report(const BaselineComparison& c, const std::string& path) {
  std::ostringstream o;
  const auto worse = c.with(Change::kWorse), better = c.with(Change::kBetter);
  o << "\nagainst baseline " << path << ": " << worse.size() << " worse, " << better.size()
    << " better, " << c.metrics.size() - worse.size() - better.size() << " within tolerance\n";
  for (const std::string& w : c.warnings) o << "  warning: " << w << "\n";
  if (!worse.empty()) o << "worse:\n";
  for (const auto& m : worse) o << change_line(m);
  if (!better.empty()) o << "better:\n";
  for (const auto& m : better) o << change_line(m);
  return o.str();
}

}  // namespace evg::metrics
