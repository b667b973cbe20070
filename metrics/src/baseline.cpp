#include "evg/metrics/baseline.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "evg/core/error.hpp"
#include "evg/metrics/score_json.hpp"
#include "score_json_detail.hpp"

namespace evg::metrics {
namespace {

using detail::MetricKind;
using nlohmann::json;

/// One comparable number: where it sits in the JSON and how to judge it.
struct Comparable {
  std::string band;  // "" for grid-wide
  std::string name;  // "occupied_f1", "accuracy_m.p95", "colour.rms_rgb.r"
  json::json_pointer pointer;
  MetricKind kind;
  bool higher_is_better;
};

std::vector<Comparable> band_comparables(const std::string& band) {
  std::vector<Comparable> out;
  const std::string at = "/bands/" + band + "/";
  for (const auto& m : detail::ratio_metrics())
    out.push_back(
        {band, m.name, json::json_pointer(at + m.name), MetricKind::kRatio, m.higher_is_better});
  for (const char* d : {"accuracy_m", "completeness_m"})
    for (const char* stat : {"mean", "median", "p95"})
      out.push_back({band, std::string(d) + "." + stat, json::json_pointer(at + d + "/" + stat),
                     MetricKind::kDistance, false});
  return out;
}

std::vector<Comparable> colour_comparables() {
  std::vector<Comparable> out;
  for (const char* m : {"mean_abs", "rms"})
    out.push_back({"", std::string("colour.") + m, json::json_pointer(std::string("/colour/") + m),
                   MetricKind::kColour, false});
  for (const char* m : {"mean_abs_rgb", "rms_rgb"})
    for (const char* ch : {"r", "g", "b"})
      out.push_back({"", std::string("colour.") + m + "." + ch,
                     json::json_pointer(std::string("/colour/") + m + "/" + ch),
                     MetricKind::kColour, false});
  return out;
}

std::vector<std::string> known_metric_names() {
  std::vector<std::string> names;
  for (const auto& c : band_comparables("all")) names.push_back(c.name);
  for (const auto& c : colour_comparables()) names.push_back(c.name);
  names.insert(names.end(), {"accuracy_m", "completeness_m", "colour"});
  return names;
}

double tolerance_for(const Tolerances& t, const Comparable& c) {
  // Most specific first: "accuracy_m.p95", then "accuracy_m" (or "colour"), then the kind.
  if (auto it = t.per_metric.find(c.name); it != t.per_metric.end()) return it->second;
  const std::string prefix = c.name.substr(0, c.name.find('.'));
  if (auto it = t.per_metric.find(prefix); it != t.per_metric.end()) return it->second;
  switch (c.kind) {
    case MetricKind::kRatio:
      return t.ratio;
    case MetricKind::kDistance:
      return t.distance_m;
    case MetricKind::kColour:
      return t.colour;
  }
  return 0;
}

json read_baseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot open the baseline for reading");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {  // parse_error; out_of_range for 1e999
    throw IoError(path, std::string("the baseline is not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != kScoreFormat)
    throw InputError(path, 0, "format", std::string("is not '") + kScoreFormat + "'");
  if (j.value("schema_version", 0) != kScoreSchemaVersion)
    throw InputError(path, 0, "schema_version", "must be " + std::to_string(kScoreSchemaVersion));
  if (!j.contains("bands") || !j["bands"].is_object())
    throw InputError(path, 0, "bands", "missing or not an object");
  for (const auto& [name, band] : j["bands"].items())
    if (!band.is_object()) throw InputError(path, 0, "bands." + name, "is not an object");
  return j;
}

/// The number at pointer: nullopt for null; throws on a wrong type.
std::optional<double> number_at(const json& j, const json::json_pointer& p, const std::string& file,
                                bool* missing) {
  *missing = !j.contains(p);
  if (*missing || j.at(p).is_null()) return std::nullopt;
  if (!j.at(p).is_number()) throw InputError(file, 0, p.to_string(), "is not a number");
  return j.at(p).get<double>();
}

MetricComparison judge(const Comparable& c, const json& base, const json& now,
                       const std::string& file, double tolerance) {
  MetricComparison m{c.band, c.name, std::nullopt, std::nullopt, tolerance, Change::kSame, ""};
  bool base_missing = false, now_missing = false;
  m.baseline = number_at(base, c.pointer, file, &base_missing);
  m.current = number_at(now, c.pointer, "(this run)", &now_missing);
  if (now_missing && !base_missing) {
    m.change = Change::kWorse;
    m.note = "missing from this run";
  } else if (m.baseline && !m.current) {
    m.change = Change::kWorse;
    m.note = "now undefined";
  } else if (!m.baseline && m.current) {
    m.change = Change::kBetter;
    m.note = base_missing ? "not in the baseline" : "now defined";
  } else if (m.baseline && m.current) {
    const double gain = (*m.current - *m.baseline) * (c.higher_is_better ? 1 : -1);
    if (gain > tolerance) m.change = Change::kBetter;
    if (gain < -tolerance) m.change = Change::kWorse;
  }
  return m;
}

void warn_on_other_truth(const json& base, const json& now, BaselineComparison& out) {
  for (const char* count : {"observed", "truly_occupied"}) {
    const auto p = json::json_pointer(std::string("/bands/all/counts/") + count);
    if (base.contains(p) && now.contains(p) && base.at(p) != now.at(p))
      out.warnings.push_back(std::string("the baseline was scored against another truth: ") +
                             count + " cells " + base.at(p).dump() + " then, " + now.at(p).dump() +
                             " now");
  }
}

BaselineComparison compare_parsed(const GridScore& current, const json& base,
                                  const std::string& baseline_path, const Tolerances& tolerances) {
  const json now = json::parse(score_to_json(current));
  BaselineComparison out;
  warn_on_other_truth(base, now, out);
  std::vector<Comparable> all;
  for (const auto& [band, ignored] : base["bands"].items()) {
    const auto more = band_comparables(band);
    all.insert(all.end(), more.begin(), more.end());
  }
  for (const auto& [band, ignored] : now["bands"].items())
    if (!base["bands"].contains(band))
      out.warnings.push_back("band '" + band + "' is new: no baseline to compare with");
  if (base.contains("colour") || now.contains("colour")) {
    const auto more = colour_comparables();
    all.insert(all.end(), more.begin(), more.end());
  }
  for (const Comparable& c : all)
    out.metrics.push_back(judge(c, base, now, baseline_path, tolerance_for(tolerances, c)));
  return out;
}

}  // namespace

void Tolerances::validate() const {
  for (const auto& [name, v] : std::map<std::string, double>{
           {"ratio", ratio}, {"distance", distance_m}, {"colour", colour}})
    if (!(v >= 0) || !std::isfinite(v))
      throw InputError("tolerance", 0, name, "must be a finite number >= 0");
  const auto known = known_metric_names();
  for (const auto& [name, v] : per_metric) {
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError("tolerance", 0, name,
                       "is not a metric name (e.g. occupied_f1, accuracy_m.p95, colour.rms)");
    if (!(v >= 0) || !std::isfinite(v))
      throw InputError("tolerance", 0, name, "must be a finite number >= 0");
  }
}

void Tolerances::set_from_text(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("--tolerance", 0, text, "expected KEY=VALUE, e.g. ratio=0.01");
  const std::string key = text.substr(0, eq), number = text.substr(eq + 1);
  double v = 0;
  try {
    std::size_t used = 0;
    v = std::stod(number, &used);
    if (used != number.size()) throw std::invalid_argument(number);
  } catch (const std::exception&) {
    throw InputError("--tolerance", 0, key, "'" + number + "' is not a number");
  }
  Tolerances changed = *this;  // a rejected value leaves this unchanged
  if (key == "ratio") {
    changed.ratio = v;
  } else if (key == "distance") {
    changed.distance_m = v;
  } else if (key == "colour") {
    changed.colour = v;
  } else {
    changed.per_metric[key] = v;
  }
  changed.validate();
  *this = std::move(changed);
}

std::vector<MetricComparison> BaselineComparison::with(Change change) const {
  std::vector<MetricComparison> out;
  for (const auto& m : metrics)
    if (m.change == change) out.push_back(m);
  return out;
}

BaselineComparison compare_to_baseline(const GridScore& current, const std::string& baseline_path,
                                       const Tolerances& tolerances) {
  tolerances.validate();
  try {
    return compare_parsed(current, read_baseline(baseline_path), baseline_path, tolerances);
  } catch (const json::exception& e) {  // a key of the wrong type somewhere in the file
    throw InputError(baseline_path, 0, "", std::string("unexpected contents: ") + e.what());
  }
}

}  // namespace evg::metrics
