#pragma once
// Trinocular matching: SSD of round colour windows with a clipped mean-difference term, stepped
// along the interest camera's ray, with a fine search around the nominal track in every other
// camera. match_features() is the fast kernel (tested against the plain loops of the private
// matcher_reference.hpp).
#include <vector>

#include "evg/core/match_curve.hpp"
#include "evg/core/rig.hpp"
#include "evg/stereo/interest.hpp"
#include "evg/stereo/rectify.hpp"
#include "evg/stereo/stereo_params.hpp"

namespace evg::mapper {

/// One row of a window: pixels (dx0 .. dx0 + length - 1, dy) around the centre.
struct WindowRun {
  int dy = 0;
  int dx0 = 0;
  int length = 0;
};

struct MatchWindow {
  std::vector<WindowRun> runs;
  int radius = 0;  ///< largest |dx| or |dy| [px]
  int area = 0;    ///< pixels in the window

  /// Round: the disc x^2 + y^2 <= R^2 whose pixel count is nearest `area_px`. Square: the
  /// s x s square with s^2 nearest `area_px` (even sides reach one pixel further left/up).
  [[nodiscard]] static MatchWindow make(double area_px, bool round);
};

/// One view, ready to match: the ideal cameras in the world and their rectified images.
struct MatchView {
  std::vector<int> cameras;          ///< rig index per slot
  std::vector<CameraModel> models;   ///< ideal camera per slot
  std::vector<Pose> T_world_camera;  ///< per slot
  std::vector<MatchImage> images;    ///< per slot
  std::vector<MatchImage> means;     ///< per slot: window mean at each pixel (same layout);
                                     ///< empty where the view was prepared for ranging only
};

/// Everything the cost of one view needs besides the images.
struct MatchSetup {
  StereoParams params;
  MatchWindow window;
  [[nodiscard]] int margin_px() const { return window.radius + params.fine_radius_px; }
  [[nodiscard]] int border_px() const { return margin_px() + 2; }
};

[[nodiscard]] MatchSetup make_match_setup(const StereoParams& params);

/// Per-pixel window means of an image (RGBX, same layout and border).
[[nodiscard]] MatchImage window_means(const MatchImage& image, const MatchWindow& window);

/// The match cost of the window at (ax, ay) in slot `sa` against the window at (bx, by) in slot
/// `sb`, straight from its definition in double: the mean over the window's pixels and channels
/// of (a - b - m_c)^2, m_c the difference of the channel means (view.means, which must be
/// there: StereoRanger::prepare) clipped to +-mean_clip. The fast matcher computes the same in
/// fixed point; self-calibration's 2-D search and the reference matcher call this.
[[nodiscard]] double window_cost(const MatchView& view, const MatchSetup& setup, int sa, int ax,
                                 int ay, int sb, int bx, int by);

/// Range hypotheses [m] along the ray from slot `slot` through `dir_world`: steps of about
/// params.step_px in the fastest-moving other camera, never below params.voxel_m, keeping only
/// ranges every other camera sees with the fine search and window inside its image.
[[nodiscard]] std::vector<float> range_hypotheses(const MatchView& view, const MatchSetup& setup,
                                                  int slot, const Vec3& dir_world);

/// What the fine search chose at a feature's best hypothesis in one other camera: the
/// displacement of the match from where the rectified geometry puts it (the rubber sheet's
/// evidence, rubber_sheet.hpp).
struct FineMatch {
  int from_slot = -1;          ///< the interest camera's slot; -1: no best hypothesis
  int to_slot = -1;            ///< the other camera's slot
  Vec2 from_pixel{0, 0};       ///< the feature's pixel in its own rectified image [px]
  Vec2 nominal{0, 0};          ///< exact track pixel at the best hypothesis [px]
  Vec2 displacement{0, 0};     ///< chosen pixel minus nominal [px] (sub-pixel: the nominal is)
  Vec2 track_direction{1, 0};  ///< unit direction the track moves along with range
};

/// The match curve of every interest point (TBB over features; deterministic). With `fine`,
/// also the fine search's choice at each feature's best hypothesis: entry i * (slots - 1) + k
/// for point i's k-th other camera (in slot order).
[[nodiscard]] std::vector<RangedFeature> match_features(const MatchView& view,
                                                        const MatchSetup& setup,
                                                        const std::vector<InterestPoint>& points,
                                                        std::vector<FineMatch>* fine = nullptr);

}  // namespace evg::mapper
