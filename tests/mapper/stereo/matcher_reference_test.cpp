// The fast matcher (SIMD windows, cost cache, TBB) against the plain double-precision loops.
#include "matcher_reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "evg/core/error.hpp"
#include "evg/stereo/stereo.hpp"
#include "evg/testing/stereo_synthetic.hpp"
#include "matcher_kernel.hpp"
#include "matcher_tracks.hpp"

namespace evg::mapper {
namespace {

Rig small_rig() {
  EquilateralRigParams p;
  p.width = 240;
  p.height = 180;
  Rig rig = make_equilateral_rig(p);
  rig.cameras[1].model.k1 = -0.05;  // distortion exercises the remap
  return rig;
}

void expect_same_curves(const StereoParams& params, const SyntheticShot& shot, const Rig& rig) {
  const StereoRanger ranger(rig, params);
  const MatchView view = ranger.prepare(shot.images, Pose::Identity());
  auto points =
      pick_interest_points(view.images, ranger.sectors(), params, ranger.setup().window.radius + 1);
  ASSERT_GE(points.size(), 20u);
  points.resize(20);
  const auto fast = match_features(view, ranger.setup(), points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const RangedFeature ref = match_feature_reference(view, ranger.setup(), points[i]);
    ASSERT_EQ(fast[i].ranges, ref.ranges);
    ASSERT_EQ(fast[i].costs.size(), ref.costs.size());
    for (std::size_t h = 0; h < ref.costs.size(); ++h)
      ASSERT_NEAR(fast[i].costs[h], ref.costs[h], 1e-3 * (1.0 + std::abs(ref.costs[h])))
          << "feature " << i << " hypothesis " << h;
    const float best_ref = ref.costs[ref.best];
    EXPECT_NEAR(fast[i].costs[fast[i].best], best_ref, 1e-3 * (1.0 + best_ref));
  }
}

class FastVsReference : public ::testing::Test {
 protected:
  Rig rig = small_rig();
  SyntheticShot shot =
      render_synthetic(SyntheticScene::corridor(-0.5, 3.0, 1.0), rig, Pose::Identity(),
                       {{0, {0, 0}}, {9, {0.4, 0}}, {-25, {0, 0.6}}});
  StereoParams base() const {
    StereoParams p;
    p.max_features = 200;
    return p;
  }
};

TEST_F(FastVsReference, DefaultParameters) { expect_same_curves(base(), shot, rig); }

TEST_F(FastVsReference, Ablations) {
  StereoParams p = base();
  p.mean_clip = 0;
  expect_same_curves(p, shot, rig);
  p = base();
  p.round_window = false;
  expect_same_curves(p, shot, rig);
  p = base();
  p.colour = false;
  expect_same_curves(p, shot, rig);
  p = base();
  p.fine_radius_px = 0;
  expect_same_curves(p, shot, rig);
  p = base();
  p.cameras = {1, 2};
  expect_same_curves(p, shot, rig);
}

// Full-range fixed-point values (0 and 255 grey included) in an image whose windows touch its
// right edge, so the 16-lane loads run into the slack past the last pixel.
TEST(WindowKernel, VectorisedEqualsPortableAndExact) {
  for (const bool round : {true, false}) {
    MatchImage img(23, 17, 0, 3);
    for (std::size_t i = 0; i < img.data.size(); ++i)
      img.data[i] = (i % 4 == 3) ? 0.0f : float((i * 7919) % 4081) / kFixedPerGrey;
    img.at(20, 12)[0] = 255.0f, img.at(19, 12)[1] = 0.0f;
    const PackedImage packed = pack_image(img);
    const MatchWindow window = MatchWindow::make(65, round);
    const auto spans = packed_spans(window, packed);
    std::vector<std::int16_t> patch;
    gather_patch(packed.at(5, 5), spans, &patch);
    ASSERT_EQ(int(patch.size()), patch_lanes(spans));
    const int cx = packed.width - 1 - window.radius, cy = packed.height - 1 - window.radius;
    std::int64_t exact = 0, energy = 0, sum_g = 0;
    for (const WindowRun& r : window.runs)
      for (int dx = r.dx0; dx < r.dx0 + r.length; ++dx)
        for (int c = 0; c < 3; ++c) {
          const auto a = std::int64_t(std::lround(img.at(5 + dx, 5 + r.dy)[c] * kFixedPerGrey));
          const auto b = std::int64_t(std::lround(img.at(cx + dx, cy + r.dy)[c] * kFixedPerGrey));
          exact += a * b, energy += b * b, sum_g += c == 1 ? b : 0;
        }
    const std::int16_t* centre = packed.at(cx, cy);
    EXPECT_EQ(window_dot(patch.data(), centre, spans.data(), int(spans.size())), exact);
    EXPECT_EQ(window_dot_portable(patch.data(), centre, spans.data(), int(spans.size())), exact);
    std::int64_t run[6];  // the run kernel (four at once, then singles) up to the last centre
    window_dot_run(patch.data(), packed.at(cx - 5, cy), 3, 6, spans.data(), int(spans.size()), run);
    for (int i = 0; i < 6; ++i)
      EXPECT_EQ(run[i], window_dot_portable(patch.data(), packed.at(cx - 5 + i, cy), spans.data(),
                                            int(spans.size())));
    EXPECT_EQ(run[5], exact);
    const WindowStatsTable stats = window_stats(packed, window);
    EXPECT_EQ(stats.energy(cx, cy), double(energy));
    EXPECT_FLOAT_EQ(stats.mean(1, cx, cy), float(sum_g) / (window.area * kFixedPerGrey));
    EXPECT_EQ(stats.energy(0, 0), 0.0);  // the window would leave the image
  }
}

// The row cost kernel (vector code where the CPU has it, with a masked tail) against the
// plain formula, and the formula against its definition, with clipped and unclipped means.
TEST(WindowKernel, RowCostsEqualPlainFormula) {
  MatchImage img(40, 20, 0, 3);
  for (std::size_t i = 0; i < img.data.size(); ++i)
    img.data[i] = (i % 4 == 3) ? 0.0f : float((i * 7919) % 4081) / kFixedPerGrey;
  for (int x = 20; x < 40; ++x)
    for (int y = 0; y < 20; ++y) img.at(x, y)[2] = 250.0f;  // far beyond the clip
  const PackedImage packed = pack_image(img);
  const MatchWindow window = MatchWindow::make(65, true);
  const auto spans = packed_spans(window, packed);
  const WindowStatsTable stats = window_stats(packed, window);
  std::vector<std::int16_t> patch;
  gather_patch(packed.at(6, 8), spans, &patch);
  CostTerms a;
  a.energy = stats.energy(6, 8);
  for (int c = 0; c < 3; ++c) a.mean[c] = stats.mean(c, 6, 8);
  a.clip = 20, a.area = float(window.area), a.samples = float(3 * window.area);
  const int x0 = 5, y = 9, count = 27;  // three vectors of 8 and a tail of 3
  std::vector<std::int64_t> dots(count);
  window_dot_run(patch.data(), packed.at(x0, y), 3, count, spans.data(), int(spans.size()),
                 dots.data());
  std::vector<float> costs(count + 1, -1.0f), fused(count + 1, -1.0f);
  window_costs_run(a, stats, x0, y, count, dots.data(), costs.data());
  window_costs_row(patch.data(), a, packed, spans, stats, x0, y, count, fused.data());
  EXPECT_EQ(costs[count], -1.0f);  // the masked tail writes nothing past the row
  EXPECT_EQ(fused[count], -1.0f);
  for (int i = 0; i < count; ++i) {
    const float plain = window_cost_portable(a, stats, x0 + i, y, dots[i]);
    EXPECT_NEAR(costs[i], plain, 1e-5 * (1 + plain)) << "pixel " << i;
    EXPECT_EQ(fused[i], costs[i]) << "pixel " << i;
    double direct = 0;  // sum of (a - b - m_c)^2 over the window, m_c the clipped mean difference
    for (int c = 0; c < 3; ++c) {
      const double m = std::clamp(double(a.mean[c]) - stats.mean(c, x0 + i, y), -20.0, 20.0);
      for (const WindowRun& r : window.runs)
        for (int dx = r.dx0; dx < r.dx0 + r.length; ++dx) {
          const double d = img.at(6 + dx, 8 + r.dy)[c] - img.at(x0 + i + dx, y + r.dy)[c] - m;
          direct += d * d;
        }
    }
    EXPECT_NEAR(plain, direct / (3 * window.area), 1e-3 * (1 + plain)) << "pixel " << i;
  }
}

// Products of 4080 * 4080 summed over a large window overflow int32 lanes unless widened.
TEST(WindowKernel, LargeBrightWindowDoesNotOverflow) {
  MatchImage img(80, 80, 0, 3);
  for (float& v : img.data) v = 255.0f;
  const PackedImage packed = pack_image(img);
  const MatchWindow window = MatchWindow::make(1600, true);
  const auto spans = packed_spans(window, packed);
  std::vector<std::int16_t> patch;
  gather_patch(packed.at(40, 40), spans, &patch);
  const std::int64_t expected = std::int64_t(window.area) * 3 * 4080 * 4080;
  EXPECT_EQ(window_dot(patch.data(), packed.at(40, 40), spans.data(), int(spans.size())), expected);
  std::int64_t run[5];
  window_dot_run(patch.data(), packed.at(38, 40), 3, 5, spans.data(), int(spans.size()), run);
  for (const std::int64_t r : run) EXPECT_EQ(r, expected);
  const WindowStatsTable stats = window_stats(packed, window);
  EXPECT_EQ(stats.energy(40, 40), double(expected));
}

TEST(MatchWindow, RoundAndSquareAreas) {
  const MatchWindow round = MatchWindow::make(65, true);
  EXPECT_EQ(round.area, 69);  // the discs nearest 65 px hold 61 and 69; ties go larger
  EXPECT_EQ(round.radius, 4);
  for (std::size_t i = 0; i < round.runs.size(); ++i) {
    const auto& r = round.runs[i];
    EXPECT_EQ(r.dx0, -(r.length / 2));                                  // symmetric rows
    EXPECT_EQ(r.length, round.runs[round.runs.size() - 1 - i].length);  // and columns
  }
  const MatchWindow square = MatchWindow::make(65, false);
  EXPECT_EQ(square.area, 64);
  EXPECT_THROW((void)MatchWindow::make(0, true), InputError);
}

TEST(RangeHypotheses, PixelStepsFarAndVoxelStepsNear) {
  const Rig rig = small_rig();
  const auto shot = render_synthetic(SyntheticScene::wall(2.0), rig, Pose::Identity());
  StereoParams p;
  const StereoRanger ranger(rig, p);
  const MatchView view = ranger.prepare(shot.images, Pose::Identity());
  const Vec3 dir = feature_direction(view, 2, 120, 150);
  const auto ranges = range_hypotheses(view, ranger.setup(), 2, dir);
  ASSERT_GT(ranges.size(), 20u);
  const auto tracks = feature_tracks(view, 2, dir);
  int pixel_steps = 0, voxel_steps = 0;
  for (std::size_t h = 1; h < ranges.size(); ++h) {
    const double step = ranges[h] - ranges[h - 1];
    double moved = 0;
    for (const Track& t : tracks)
      moved = std::max(moved, (t.pixel(ranges[h]) - t.pixel(ranges[h - 1])).norm());
    if (std::abs(step - p.voxel_m) < 1e-4) {
      ++voxel_steps;
      EXPECT_GE(moved, 0.95 * p.step_px);  // near: a voxel moves more than a pixel
    } else {
      ++pixel_steps;
      EXPECT_NEAR(moved, p.step_px, 0.01) << "at " << ranges[h] << " m";
    }
  }
  EXPECT_GT(pixel_steps, 10);
  EXPECT_GT(voxel_steps, 5);
}

}  // namespace
}  // namespace evg::mapper

namespace evg::mapper {
namespace {

TEST(TrackCentre, RoundsAsLround) {
  for (const double v : {0.0, 0.5, -0.5, 1.5, -1.5, 2.5, 0.49999999999999994, -0.49999999999999994,
                         639.5, 639.4999999, -3.7, 1e6 - 0.5, 123456.5000001})
    EXPECT_EQ(round_to_int(v), int(std::lround(v))) << v;
}

}  // namespace
}  // namespace evg::mapper
