// Learning on an analytic scene: a wall of known colours, ranged by synthetic match curves
// whose minimum sits at the true range, seen by a small trinocular rig from two places.
#include <gtest/gtest.h>

#include <random>

#include "evg/core/error.hpp"
#include "evg/learn/learn.hpp"
#include "evg/test/temp_dir.hpp"
#include "evg/views/views.hpp"

namespace evg::mapper {
namespace {

constexpr double kWallX = 1.5;  // the wall's front face; cells i = 30 of 0.05 m

GridSpec scene_spec() {
  GridSpec s;
  s.dims = CellIndex(40, 40, 20);
  s.cell_size = 0.05;
  return s;
}

Rig small_rig() {
  EquilateralRigParams p;
  p.width = 96;
  p.height = 72;
  return make_equilateral_rig(p);
}

const std::vector<Pose>& rig_poses() {
  static const std::vector<Pose> poses = {make_pose(Vec3(0.3, 1.0, 0.5), 0.0),
                                          make_pose(Vec3(0.4, 0.8, 0.5), 0.25),
                                          make_pose(Vec3(0.35, 1.2, 0.45), -0.25)};
  return poses;
}

Rgb8 wall_colour(const Vec3& hit, const GridSpec& spec) {
  const CellIndex c = spec.cell_of(hit);
  return {Rgb8::value_type((c.y() * 37 + c.z() * 11) % 251),
          Rgb8::value_type((c.y() * 13 + c.z() * 71) % 241), Rgb8::value_type(c.z() * 12)};
}

/// Ray from camera `cam` of view `v` through `pixel` to the wall: distance, or 0 if missed.
double wall_distance(const Pose& T_world_camera, const CameraModel& m, const Vec2& pixel,
                     Vec3* dir_world) {
  *dir_world = T_world_camera.linear() * m.ray(pixel);
  if (dir_world->x() <= 1e-6) return 0;
  const double t = (kWallX - T_world_camera.translation().x()) / dir_world->x();
  const Vec3 hit = T_world_camera.translation() + t * *dir_world;
  return scene_spec().contains(scene_spec().cell_of(hit)) ? t : 0.0;
}

ViewRanges synthetic_ranges(const Rig& rig, std::size_t v, std::mt19937& rng) {
  ViewRanges out;
  out.view_id = "v" + std::to_string(v);
  std::uniform_real_distribution<float> chance(60.0f, 400.0f);
  for (std::size_t c = 0; c < rig.size(); ++c) {
    const Pose T = rig.T_world_camera(rig_poses()[v], c);
    for (int y = 4; y < 72; y += 6) {
      for (int x = 4; x < 96; x += 6) {
        RangedFeature f;
        f.camera = int(c);
        f.pixel = Vec2(x, y);
        f.origin_world = T.translation();
        const double d = wall_distance(T, rig.cameras[c].model, f.pixel, &f.direction_world);
        if (d <= 0) continue;
        for (int k = 0; k < 80; ++k) {
          f.ranges.push_back(float(0.3 + 0.04 * k));
          f.costs.push_back(chance(rng));
        }
        f.best = int(std::lround((d - 0.3) / 0.04));
        if (f.best < 0 || f.best >= 80) continue;
        f.ranges[f.best] = float(d);
        f.costs[f.best] = 0.5f;
        out.features.push_back(std::move(f));
      }
    }
  }
  return out;
}

ColourSource render_wall(const Rig& rig, std::size_t v, std::size_t c) {
  ColourSource s;
  s.view_id = "v" + std::to_string(v);
  s.camera = rig.cameras[c].model;
  s.T_world_camera = rig.T_world_camera(rig_poses()[v], c);
  s.image = ImageU8(s.camera.width, s.camera.height, 3, 0);
  for (int y = 0; y < s.camera.height; ++y) {
    for (int x = 0; x < s.camera.width; ++x) {
      Vec3 dir;
      const double d = wall_distance(s.T_world_camera, s.camera, Vec2(x, y), &dir);
      if (d <= 0) continue;
      const Rgb8 rgb = wall_colour(s.T_world_camera.translation() + d * dir, scene_spec());
      for (int ch = 0; ch < 3; ++ch) s.image.at(x, y, ch) = rgb[ch];
    }
  }
  return s;
}

const LearnData& scene() {
  static const LearnData data = [] {
    LearnData d;
    d.spec = scene_spec();
    d.rig = small_rig();
    std::mt19937 rng(11);
    for (std::size_t v = 0; v < rig_poses().size(); ++v) {
      d.ranges.push_back(synthetic_ranges(d.rig, v, rng));
      for (std::size_t c = 0; c < d.rig.size(); ++c) d.sources.push_back(render_wall(d.rig, v, c));
    }
    return d;
  }();
  return data;
}

/// The scene with its last view's matches all 30% short: a phantom in front of the wall.
LearnData with_short_view() {
  LearnData d = scene();
  for (RangedFeature& f : d.ranges.back().features)
    for (float& r : f.ranges) r *= 0.7f;
  return d;
}

/// The last view's share of all the views' features.
double last_view_share(const LearnData& d) {
  std::size_t all = 0;
  for (const ViewRanges& v : d.ranges) all += v.features.size();
  return double(d.ranges.back().features.size()) / double(all);
}

LearnOptions quick_options() {
  LearnOptions o;
  o.parameters = learned_parameters_by_name({"occupied_weight", "empty_weight"});
  o.max_evals = 8;
  o.pixel_stride = 1;
  o.prior_probe = false;
  return o;
}

TEST(LearnCriterion, AModelThatMapsNothingScoresWorse) {
  const LearnOptions o = quick_options();
  const Criterion good = evaluate_criterion(scene(), SensorModel{}, o);
  SensorModel blind;
  blind.occupied_weight = 0.0;  // no occupied evidence: the lean grid is empty
  const Criterion bad = evaluate_criterion(scene(), blind, o);
  EXPECT_LT(good.miss_fraction, 0.6);  // the default model's cautious carving leaves gaps
  EXPECT_GT(bad.miss_fraction, good.miss_fraction);
  EXPECT_GT(bad.score, good.score);
}

// Prediction: the training image is held out of the lean grid's paint and predicted from it;
// the blind model predicts nothing and pays the image's variance for it.
TEST(LearnCriterion, PredictingTheTrainingImagesPricesAnEmptyGrid) {
  LearnData data = scene();
  data.sources.back().kind = io::ViewKind::kTraining;  // the last view's top camera
  LearnOptions o = quick_options();
  o.prediction_weight = 1.0;
  const Criterion good = evaluate_criterion(data, SensorModel{}, o);
  SensorModel blind;
  blind.occupied_weight = 0.0;
  const Criterion bad = evaluate_criterion(data, blind, o);
  EXPECT_GT(good.predicted_fraction, 0.3);
  EXPECT_EQ(bad.predicted_fraction, 0.0);
  EXPECT_GT(bad.prediction_cost, good.prediction_cost);
  o.prediction_weight = 0.0;
  const Criterion off = evaluate_criterion(data, SensorModel{}, o);
  EXPECT_EQ(off.prediction_cost, 0.0);
  // The score carries the weighted cost; the lean grid paints without the training image.
  const double parts = 0.5 * (good.upper_variance + good.lower_variance) +
                       o.unknown_penalty * good.unknown_fraction +
                       o.miss_penalty * good.miss_fraction + 1.0 * good.prediction_cost;
  EXPECT_NEAR(good.score, parts, 1e-9 * parts);
  EXPECT_NE(good.upper_variance, off.upper_variance);
  o.prediction_weight = 1.0;
  EXPECT_THROW((void)evaluate_criterion(scene(), SensorModel{}, o), InputError);  // none held out
}

// Contradiction: the views' best matches that lie in cells the map calls empty. On the wall
// every match is where the wall is, and the hand-set model keeps them all; a model whose empty
// weight is ten times the hand-set one eats into the wall's face. A third view whose matches all
// fall 30% short puts a phantom in front of the wall, in space the other two views' rays carve.
TEST(LearnCriterion, MatchesInCellsCalledEmptyAreContradicted) {
  LearnOptions o = quick_options();
  EXPECT_EQ(evaluate_criterion(scene(), SensorModel{}, o).contradicted_fraction, 0.0);
  SensorModel carving;
  carving.empty_weight = 2.0;
  const Criterion clean = evaluate_criterion(scene(), carving, o);
  EXPECT_GT(clean.contradicted_fraction, 0.02);
  LearnData phantom = with_short_view();
  const Criterion short_view = evaluate_criterion(phantom, carving, o);
  const double short_share = last_view_share(phantom);
  EXPECT_GT(short_view.contradicted_fraction, clean.contradicted_fraction + 0.4 * short_share);
  EXPECT_LE(short_view.contradicted_fraction, short_share + 1e-9);
  // Off by default; weighed into the score when on.
  o.contradiction_penalty = 1000.0;
  const Criterion priced = evaluate_criterion(phantom, carving, o);
  EXPECT_NEAR(priced.score - short_view.score, 1000.0 * short_view.contradicted_fraction, 1e-6);
  o.contradiction_penalty = -1.0;
  EXPECT_THROW(o.validate(), InputError);
}

// Held out, each half of the stops' matches meet the other half's map only, so a match has no
// occupied evidence of its own ray: the hand-set model still keeps every wall match, but the
// short view's phantom, which its own rays hold up in the full map, is carved by the others.
TEST(LearnCriterion, HeldOutContradictionGivesNoMatchItsOwnSupport) {
  LearnOptions own = quick_options(), held = own;
  held.contradiction_held_out = true;
  EXPECT_EQ(evaluate_criterion(scene(), SensorModel{}, held).contradicted_fraction, 0.0);
  LearnData phantom = with_short_view();
  const double short_share = last_view_share(phantom);
  const double kept = evaluate_criterion(phantom, SensorModel{}, own).contradicted_fraction;
  // Halves by stop: the first two views at one stop, the short one alone at the other, so its
  // matches meet the map of both true views, whose rays carve where the phantom lies.
  phantom.ranges_stops = {4, 4, 9};
  const double carved = evaluate_criterion(phantom, SensorModel{}, held).contradicted_fraction;
  EXPECT_LT(kept, 0.01);
  EXPECT_GT(carved, kept + 0.6 * short_share);
  EXPECT_LE(carved, short_share + 1e-9);
  // Without stops every view is its own: halves {0, 2} and {1}; view 1 carves less of the
  // phantom, but more than nothing.
  phantom.ranges_stops.clear();
  EXPECT_GT(evaluate_criterion(phantom, SensorModel{}, held).contradicted_fraction, kept);
  phantom.ranges_stops = {4, 9};
  EXPECT_THROW((void)evaluate_criterion(phantom, SensorModel{}, held), ShapeError);
}

// Above the start: the start model's own fraction is the reference, so the start pays nothing
// and every later model pays the price on its excess alone, none for carving less.
TEST(LearnCriterion, AboveStartPricesOnlyTheExcessOverTheStartModel) {
  LearnData phantom = with_short_view();
  phantom.ranges_stops = {4, 4, 9};
  LearnOptions unpriced = quick_options();
  unpriced.contradiction_held_out = true;
  unpriced.max_evals = 5;
  LearnOptions o = unpriced;
  o.contradiction_penalty = 1000.0;
  o.contradiction_above_start = true;
  const LearnResult r = learn_sensor_model(phantom, SensorModel{}, o, "", false);
  ASSERT_EQ(r.history.size(), 5u);
  const double reference = r.history[0].criterion.contradicted_fraction;
  EXPECT_GT(reference, 0.1);  // the phantom, held out
  bool some_paid = false, some_below = false;
  for (const LearnEvaluation& e : r.history) {
    SensorModel m;
    for (std::size_t i = 0; i < o.parameters.size(); ++i)
      m.*sensor_parameter_member(o.parameters[i].name) = e.values[i];
    const Criterion plain = evaluate_criterion(phantom, m, unpriced);
    const double excess = std::max(0.0, plain.contradicted_fraction - reference);
    EXPECT_NEAR(e.criterion.score, plain.score + 1000.0 * excess, 1e-6);
    some_paid |= excess > 0;
    some_below |= plain.contradicted_fraction < reference;
  }
  EXPECT_TRUE(some_paid || some_below);  // the optimiser moved the fraction off the start's
  o.contradiction_reference = 1.5;
  EXPECT_THROW(o.validate(), InputError);
}

TEST(LearnOptions, RejectBadValuesByName) {
  LearnOptions o;
  o.algorithm = "newton";
  EXPECT_THROW(o.validate(), InputError);
  EXPECT_THROW((void)learned_parameters_by_name({"warp_factor"}), InputError);
  EXPECT_EQ(learned_parameters_by_name({"cell_clamp"}).size(), 1u);  // outside the default set
}

TEST(Learn, ImprovesABadStartAndResumesExactly) {
  SensorModel bad;
  bad.occupied_weight = 0.35;
  bad.empty_weight = 1.9;
  test::TempDir tmp;
  const std::string cp = tmp.file("cp.json");
  LearnOptions o = quick_options();
  o.max_evals = 4;
  const LearnResult part = learn_sensor_model(scene(), bad, o, cp, false);
  ASSERT_EQ(part.history.size(), 4u);
  EXPECT_EQ(read_learn_checkpoint(cp, o.parameters).size(), 4u);
  o.max_evals = 9;
  const LearnResult resumed = learn_sensor_model(scene(), bad, o, cp, true);
  const LearnResult fresh = learn_sensor_model(scene(), bad, o, "", false);
  EXPECT_EQ(resumed.resumed, 4u);
  ASSERT_EQ(resumed.history.size(), fresh.history.size());
  for (std::size_t i = 0; i < fresh.history.size(); ++i) {
    EXPECT_EQ(resumed.history[i].values, fresh.history[i].values);
    EXPECT_DOUBLE_EQ(resumed.history[i].criterion.score, fresh.history[i].criterion.score);
  }
  EXPECT_LT(fresh.best_evaluation.criterion.score, fresh.history[0].criterion.score);
  EXPECT_EQ(fresh.best.occupied_weight, fresh.best_evaluation.values[0]);
  const ImageU8 plot = plot_learning_curve(fresh.history);
  EXPECT_EQ(plot.width, 640);
}

// BOBYQA moves a first point within its first step (a tenth of the box) of a bound before it
// evaluates it; the start model is evaluated first all the same, and the budget holds.
TEST(Learn, TheFirstEvaluationIsTheStartModelEvenNextToABound) {
  SensorModel start;
  start.empty_weight = 0.06;  // 0.005 of its box [0.05, 2] above the lower bound
  LearnOptions o = quick_options();
  o.parameters = learned_parameters_by_name({"empty_weight"});
  o.max_evals = 3;
  const LearnResult r = learn_sensor_model(scene(), start, o, "", false);
  ASSERT_EQ(r.history.size(), 3u);
  EXPECT_EQ(r.history[0].values[0], 0.06);
  EXPECT_DOUBLE_EQ(r.history[0].criterion.score, evaluate_criterion(scene(), start, o).score);
  EXPECT_EQ(r.stop_reason, "evaluation budget reached");
  for (std::size_t i = 1; i < r.history.size(); ++i)
    EXPECT_NE(r.history[i].values[0], 0.06) << "evaluation " << i << " repeats the start";
}

TEST(LearnCheckpoint, RejectsOtherParametersAndCorruptFiles) {
  test::TempDir tmp;
  const auto params = learned_parameters_by_name({"occupied_weight"});
  write_learn_checkpoint(tmp.file("cp.json"), params, {{{1.0}, Criterion{}}});
  EXPECT_EQ(read_learn_checkpoint(tmp.file("cp.json"), params).size(), 1u);
  EXPECT_THROW((void)read_learn_checkpoint(tmp.file("cp.json"),
                                           learned_parameters_by_name({"empty_weight"})),
               InputError);
  EXPECT_THROW((void)read_learn_checkpoint(tmp.file("missing.json"), params), IoError);
}

// A resume with other images or criterion options than the checkpoint's is refused, naming
// what differs: it would replay scores of another criterion.
TEST(LearnCheckpoint, RefusesAResumeWithOtherImagesOrCriterionOptions) {
  test::TempDir tmp;
  const std::string cp = tmp.file("cp.json");
  LearnOptions o = quick_options();
  o.max_evals = 2;
  (void)learn_sensor_model(scene(), SensorModel{}, o, cp, false);
  EXPECT_EQ(learn_sensor_model(scene(), SensorModel{}, o, cp, true).resumed, 2u);
  const auto refusal = [&](const LearnData& data, const LearnOptions& options) {
    try {
      (void)learn_sensor_model(data, SensorModel{}, options, cp, true);
    } catch (const InputError& e) {
      return e.key();
    }
    return std::string("(none)");
  };
  LearnOptions strided = o;
  strided.pixel_stride = 2;
  EXPECT_EQ(refusal(scene(), strided), "criterion_inputs.pixel_stride");
  LearnData fewer = scene();
  fewer.sources.pop_back();  // as --no-overhead or --no-training-camera would
  EXPECT_EQ(refusal(fewer, o), "criterion_inputs.images");
  LearnOptions priced = o;  // the contradiction price, recorded only when on, either way round
  priced.contradiction_penalty = 100.0;
  EXPECT_EQ(refusal(scene(), priced), "criterion_inputs.contradiction_penalty");
  (void)learn_sensor_model(scene(), SensorModel{}, priced, cp, false);
  EXPECT_EQ(refusal(scene(), o), "criterion_inputs.contradiction_penalty");
  LearnOptions held_out = priced;  // the held-out count, recorded only when on
  held_out.contradiction_held_out = true;
  EXPECT_EQ(refusal(scene(), held_out), "criterion_inputs.contradiction_held_out");
  LearnOptions above = priced;  // so is the reference taken from the start
  above.contradiction_above_start = true;
  EXPECT_EQ(refusal(scene(), above), "criterion_inputs.contradiction_above_start");
  (void)learn_sensor_model(scene(), SensorModel{}, o, cp, false);
  // A checkpoint from before the inputs were recorded still resumes.
  write_learn_checkpoint(cp, o.parameters, read_learn_checkpoint(cp, o.parameters));
  EXPECT_EQ(refusal(fewer, o), "(none)");
}

}  // namespace
}  // namespace evg::mapper
