#pragma once
// Learning the sensor model by colour variance (the Moravec report's criterion, with Two
// Thresholds):
// map the learning views with a candidate model, colour the lean (upper-threshold) grid from
// the ground and overhead images and the fat (lower-threshold) grid from the ground images
// only, and minimise the average of their colour variances plus penalties for seen cells left
// unknown and for rays that meet no cell. NLopt (derivative-free, bounded) proposes the models;
// every evaluation is checkpointed so a stopped run resumes where it was.
#include <functional>
#include <string>
#include <vector>

#include "evg/colour/colour.hpp"
#include "evg/core/grid.hpp"
#include "evg/core/match_curve.hpp"
#include "evg/core/progress.hpp"
#include "evg/core/rig.hpp"
#include "evg/evidence/sensor_model.hpp"
#include "evg/map/map_builder.hpp"

namespace evg::mapper {

/// One tuned parameter and the range learning searches.
struct LearnedParameter {
  std::string name;  ///< a key of sensor_parameters()
  double lower = 0;
  double upper = 1;
};

/// The dozen parameters learned by default, with search ranges narrower than validity.
[[nodiscard]] std::vector<LearnedParameter> default_learned_parameters();

/// Looks parameters up by name with the default ranges; throws evg::InputError naming the key.
[[nodiscard]] std::vector<LearnedParameter> learned_parameters_by_name(
    const std::vector<std::string>& names);

struct LearnOptions {
  std::vector<LearnedParameter> parameters = default_learned_parameters();
  int max_evals = 80;                ///< criterion evaluations, counting resumed ones
  std::string algorithm = "bobyqa";  ///< "bobyqa", "sbplx" or "neldermead"
  double initial_step = 0.1;         ///< first step, as a fraction of each range
  Thresholds thresholds;             ///< upper: the lean grid, lower: the fat grid
  double unknown_penalty = 200.0;    ///< [grey^2] per unit fraction of touched cells unknown
  double miss_penalty = 200.0;       ///< [grey^2] per unit fraction of rays meeting no cell
  /// Weight of the training-camera prediction term [1]; 0: off. When on, the lean grid is
  /// painted without the training images, which it must then predict (docs/learning.md).
  double prediction_weight = 0.0;
  /// [grey^2] per unit fraction of the learning rays' best matches that land in a cell the map
  /// calls empty: the views' own surfaces carved away by other rays (docs/learning.md); 0: off.
  double contradiction_penalty = 0.0;
  /// Count the contradiction held out: the learning stops in two alternating halves, each
  /// half's matches against the map of the other half's views, so that no match is protected
  /// by its own ray's occupied evidence (docs/learning.md). Costs two half-size maps.
  bool contradiction_held_out = false;
  /// The score gains contradiction_penalty * max(0, fraction - contradiction_reference): with a
  /// reference, only contradicting more than it costs.
  double contradiction_reference = 0.0;
  /// learn_sensor_model() takes the start model's fraction as the reference: a model may carve
  /// no more of the views' matches than the one learning began from (docs/learning.md).
  bool contradiction_above_start = false;
  int pixel_stride = 2;     ///< colour from every n-th pixel (speed)
  bool prior_probe = true;  ///< map with the Prior Probe (learns its scale)
  void validate() const;    ///< throws evg::InputError naming the field
};

/// What a criterion evaluation does not recompute: ranges and images of the learning views.
struct LearnData {
  GridSpec spec;
  Rig rig;
  std::vector<ViewRanges> ranges;  ///< stereo of the learning views (model-independent)
  /// The stop of each ranged view (same order), for the held-out contradiction's halves;
  /// empty: every view its own stop.
  std::vector<int> ranges_stops;
  std::vector<ColourSource> sources;  ///< plain images: learning views, overheads, training camera
};

/// The criterion's parts for one model.
struct Criterion {
  double score = 0;             ///< what is minimised [grey^2]
  double upper_variance = 0;    ///< lean grid, ground + overhead + training images [grey^2]
  double lower_variance = 0;    ///< fat grid, ground images [grey^2]
  double unknown_fraction = 0;  ///< touched cells (evidence != 0) left between the thresholds
  double miss_fraction = 0;     ///< mean over both grids of rays that met no cell
  /// With prediction on: the training images' predicted pixels' mean squared error against
  /// the lean grid painted from the other images [grey^2], and the fraction predicted.
  double prediction_error = 0;
  double predicted_fraction = 0;
  double prediction_cost = 0;  ///< the term weighed: ImagePrediction::mean_cost_grey2
  /// Of the learning rays' best matches inside the grid (stereo_hits), the fraction whose cell
  /// the map calls empty (with contradiction_held_out: the map of the other half's views).
  /// Computed always, weighed by contradiction_penalty.
  double contradicted_fraction = 0;
  double seconds = 0;         ///< wall time of the evaluation [s]
  double map_seconds = 0;     ///< of which mapping (evidence) [s]
  double colour_seconds = 0;  ///< of which colouring both grids [s]
};

/// Maps and colours one model (the unit learning repeats).
[[nodiscard]] Criterion evaluate_criterion(const LearnData& data, const SensorModel& model,
                                           const LearnOptions& options);

/// One evaluated point, as the checkpoint stores it.
struct LearnEvaluation {
  std::vector<double> values;  ///< parameter values, in options.parameters order
  Criterion criterion;
};

struct LearnResult {
  SensorModel best;
  LearnEvaluation best_evaluation;
  std::vector<LearnEvaluation> history;  ///< in evaluation order, resumed ones first
  std::size_t resumed = 0;               ///< evaluations taken from the checkpoint
  std::string stop_reason;
};

/// Called after each evaluation (new or resumed), for the terminal.
using LearnObserver = std::function<void(const LearnEvaluation&, std::size_t index, bool resumed)>;

/// Minimises the criterion from `start`. If `checkpoint_path` is not empty, every evaluation
/// is appended to it (rewritten atomically); with `resume`, its evaluations replay first: the
/// optimiser is deterministic, so it asks for the same points and gets the stored scores.
/// Throws evg::InputError if the checkpoint was made with other parameters.
[[nodiscard]] LearnResult learn_sensor_model(const LearnData& data, const SensorModel& start,
                                             const LearnOptions& options,
                                             const std::string& checkpoint_path, bool resume,
                                             const LearnObserver& observer = {});

/// What a criterion evaluation depends on besides the model, as a JSON text: the images
/// (view id and kind, in order), the ranged views, the stride, thresholds, penalties, the
/// prediction weight and the Prior Probe. A checkpoint keeps it so a resume cannot mix runs.
[[nodiscard]] std::string criterion_inputs(const LearnData& data, const LearnOptions& options);

/// Checkpoint file (JSON): parameter names, the criterion's inputs (criterion_inputs(); empty:
/// not recorded) and the evaluations so far.
void write_learn_checkpoint(const std::string& path, const std::vector<LearnedParameter>& params,
                            const std::vector<LearnEvaluation>& history,
                            const std::string& inputs = "");
/// Throws evg::IoError if unreadable, evg::InputError naming the file and key if malformed or
/// made with other parameters, or with other criterion inputs than `inputs` (when both the
/// file and the caller give them; checkpoints from before they were recorded are read as is).
[[nodiscard]] std::vector<LearnEvaluation> read_learn_checkpoint(
    const std::string& path, const std::vector<LearnedParameter>& params,
    const std::string& inputs = "");

/// The learning curve (score per evaluation and best so far) as a small RGB plot.
[[nodiscard]] ImageU8 plot_learning_curve(const std::vector<LearnEvaluation>& history,
                                          int width = 640, int height = 360);

}  // namespace evg::mapper
