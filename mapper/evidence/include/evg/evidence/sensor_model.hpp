#pragma once
// The stereo sensor model: every shape parameter that turns a match curve into a cone of
// log-odds evidence (docs/sensor-model.md derives each one). Saved and loaded as JSON.
#include <istream>
#include <string>
#include <vector>

namespace evg::mapper {

struct SensorModel {
  // Match curve -> probability (Bayes' rule with the curve's own histogram).
  double noise_sigma_grey = 0.5;  ///< G: noise of the correct match's RMS value [grey levels]
  int histogram_bins = 16;        ///< H: bins of the curve's own cost histogram
  double prior_far_bias = 0.5;    ///< default prior P(D=k) ~ 1 + bias * k / (n - 1) [1]
  /// Chance that the curve's dip is no surface at all (a gross mismatch): this much of the
  /// posterior is the prior itself, (1 - e) P(D=k | curve) + e P(D=k) [1]
  double gross_error_probability = 0.0;
  /// The gross-error rate falls with the curve's uniqueness u (docs/sensor-model.md):
  /// e(u) = e / (1 + (u / this)^2), so a curve with one clear dip is rarely a mismatch and one
  /// with a near rival often is. 0: the same rate for every curve [1]
  double gross_error_uniqueness = 0.0;
  double min_peak_probability = 0.0;  ///< rays whose best P(D=k) is below this are skipped [1]
  double min_uniqueness = 0.1;  ///< skip rays whose second minimum cost is < (1 + this) x best [1]

  // Range uncertainty along the ray: sigma_r = range_sigma_px * r^2 / (f b), floored.
  double range_sigma_px = 0.5;      ///< disparity uncertainty [px]
  double range_sigma_min_m = 0.01;  ///< smallest range sigma [m]
  double occupied_sharpness = 1.0;  ///< occupied peak scales as (sigma_min / sigma_r)^this [1]

  // Evidence amplitudes (log-odds).
  double occupied_weight = 1.5;       ///< log-odds added at a certain, sharp range peak [1]
  double empty_weight = 0.2;          ///< log-odds removed where the surface is surely beyond [1]
  double empty_margin_sigmas = 1.25;  ///< empty evidence stops this many sigma_r before a peak
  double empty_sharpness = 0.0;  ///< a peak's empty evidence scales as (sigma_min / sigma_r)^this

  // Cross-section and cone.
  double cone_half_width_px = 1.0;      ///< cone half angle, in interest-camera pixels [px]
  double occupied_lateral_scale = 1.5;  ///< occupied part of the cross-section is this much wider
  double min_half_width_cells = 0.5;    ///< occupied part's half width never below this [cells]
  double empty_min_half_width_cells = 0.35;  ///< empty part's half width never below this [cells]
  double lateral_edge_cells = 0.5;  ///< soft edge: weight falls from 1 to 0 over this [cells]

  // Range limits.
  double min_range_m = 0.15;  ///< no evidence nearer than this to the camera [m]
  double max_range_m = 8.0;   ///< rays whose best range is beyond this are skipped [m]

  // The grid.
  double cell_clamp = 8.0;         ///< cell log-odds are kept within [-clamp, +clamp] [1]
  double prior_probe_scale = 0.5;  ///< Prior Probe: p = 1 / (1 + exp(-scale * L)) [1/log-odds]

  // Consistency pass (map option): each ray checked against the first pass's grid.
  double consistency_free_log_odds = -1.0;     ///< drop a ray whose peak the first pass holds below
  double consistency_confirm_log_odds = 0.3;   ///< a ray whose peak is held below: no empty
  double consistency_occupied_log_odds = 0.5;  ///< stop empty evidence at a cell held above

  // Contested cells: never free once rays have put this much occupied evidence in them.
  double contested_support_log_odds = 0.1;  ///< occupied support that keeps a cell >= 0 (0: off)

  /// Throws evg::InputError naming `where` and the bad key.
  void validate(const std::string& where = "sensor model") const;
};

/// A tunable (double) parameter with the bounds learning may explore.
struct SensorParameter {
  const char* name;
  double SensorModel::*member;
  double lower;
  double upper;
  const char* unit;
};

/// All double parameters of the model, in a fixed order (the JSON keys).
[[nodiscard]] const std::vector<SensorParameter>& sensor_parameters();

/// The member of the double parameter named `name`. Throws evg::InputError naming `key` (the
/// option or file that gave the name) and the name when it is no sensor parameter.
[[nodiscard]] double SensorModel::*sensor_parameter_member(const std::string& name,
                                                           const std::string& key = "");

/// JSON text of the model (every key, with "format": "evgrid-sensor-model", "version": 1).
[[nodiscard]] std::string sensor_model_to_json(const SensorModel& model);
/// Parses JSON text; missing keys keep their defaults, unknown keys throw evg::InputError
/// naming `file`, the line and the key. The result is validated.
[[nodiscard]] SensorModel sensor_model_from_json(const std::string& text,
                                                 const std::string& file = "<json>");

/// Writes the model atomically. Throws evg::IoError.
void save_sensor_model(const std::string& path, const SensorModel& model);
/// Reads and validates a model file. Throws evg::IoError / evg::InputError.
[[nodiscard]] SensorModel load_sensor_model(const std::string& path);
/// The same reader on a model file's text in a seekable stream (an open file, or memory for
/// the fuzzers); `name` is what errors name. load_sensor_model() opens and calls this.
[[nodiscard]] SensorModel load_sensor_model_from(std::istream& in, const std::string& name);

}  // namespace evg::mapper
