// Ratios of the observed-cell counts. Every ratio is undefined (nullopt, JSON null) exactly
// when its own denominator is zero; the counts behind it are always reported.
#include <optional>

#include "evg/metrics/grid_score.hpp"

namespace evg::metrics {
namespace {

std::optional<double> ratio(std::uint64_t numerator, std::uint64_t denominator) {
  if (denominator == 0) return std::nullopt;
  return double(numerator) / double(denominator);
}

/// F1 as 2 TP / (2 TP + FP + FN): equal to the harmonic mean of precision and recall where
/// both exist, and 0 (not undefined) when only one of them does and TP is 0.
std::optional<double> f1(std::uint64_t tp, std::uint64_t fp, std::uint64_t fn) {
  return ratio(2 * tp, 2 * tp + fp + fn);
}

}  // namespace

std::uint64_t CellCounts::truly_occupied() const {
  return occupied_called_occupied + occupied_called_unknown + occupied_called_empty;
}
std::uint64_t CellCounts::truly_free() const {
  return free_called_occupied + free_called_unknown + free_called_empty;
}
std::uint64_t CellCounts::observed() const { return truly_occupied() + truly_free(); }
std::uint64_t CellCounts::predicted_occupied() const {
  return occupied_called_occupied + free_called_occupied;
}
std::uint64_t CellCounts::predicted_empty() const {
  return occupied_called_empty + free_called_empty;
}
std::uint64_t CellCounts::predicted_unknown() const {
  return occupied_called_unknown + free_called_unknown;
}

CellCounts& CellCounts::operator+=(const CellCounts& o) {
  occupied_called_occupied += o.occupied_called_occupied;
  occupied_called_unknown += o.occupied_called_unknown;
  occupied_called_empty += o.occupied_called_empty;
  free_called_occupied += o.free_called_occupied;
  free_called_unknown += o.free_called_unknown;
  free_called_empty += o.free_called_empty;
  predicted_near_true += o.predicted_near_true;
  true_near_predicted += o.true_near_predicted;
  return *this;
}

std::optional<double> occupied_precision(const CellCounts& c) {
  return ratio(c.occupied_called_occupied, c.predicted_occupied());
}
std::optional<double> occupied_recall(const CellCounts& c) {
  return ratio(c.occupied_called_occupied, c.truly_occupied());
}
std::optional<double> occupied_f1(const CellCounts& c) {
  return f1(c.occupied_called_occupied, c.free_called_occupied,
            c.truly_occupied() - c.occupied_called_occupied);
}
std::optional<double> occupied_precision_tol1(const CellCounts& c) {
  return ratio(c.predicted_near_true, c.predicted_occupied());
}
std::optional<double> occupied_recall_tol1(const CellCounts& c) {
  return ratio(c.true_near_predicted, c.truly_occupied());
}
std::optional<double> occupied_f1_tol1(const CellCounts& c) {
  // Harmonic mean of the two tolerant ratios a/A and b/B, i.e. 2ab / (aB + bA). With a = b
  // it is the exact F1, so it shares that denominator rule: undefined only when A + B = 0.
  const double a = double(c.predicted_near_true), b = double(c.true_near_predicted);
  const double big_a = double(c.predicted_occupied()), big_b = double(c.truly_occupied());
  if (big_a + big_b == 0) return std::nullopt;
  if (a == 0 || b == 0) return 0.0;
  return 2 * a * b / (a * big_b + b * big_a);
}
std::optional<double> occupied_iou(const CellCounts& c) {
  return ratio(c.occupied_called_occupied,
               c.predicted_occupied() + c.truly_occupied() - c.occupied_called_occupied);
}
std::optional<double> empty_precision(const CellCounts& c) {
  return ratio(c.free_called_empty, c.predicted_empty());
}
std::optional<double> empty_recall(const CellCounts& c) {
  return ratio(c.free_called_empty, c.truly_free());
}
std::optional<double> empty_f1(const CellCounts& c) {
  return f1(c.free_called_empty, c.occupied_called_empty, c.truly_free() - c.free_called_empty);
}
std::optional<double> empty_iou(const CellCounts& c) {
  return ratio(c.free_called_empty, c.predicted_empty() + c.truly_free() - c.free_called_empty);
}
std::optional<double> unknown_fraction(const CellCounts& c) {
  return ratio(c.predicted_unknown(), c.observed());
}
std::optional<double> false_free_rate(const CellCounts& c) {
  return ratio(c.occupied_called_empty, c.truly_occupied());
}

}  // namespace evg::metrics
