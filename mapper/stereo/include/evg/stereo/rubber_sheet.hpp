#pragma once
// The rubber sheet (the Moravec report's proposal): the fine search's displacements, averaged
// per image region over the views of a run, become a smooth correction field for each
// non-reference camera's rectification, so the search can shrink (docs/stereo.md).
#include <string>
#include <vector>

#include "evg/core/rig.hpp"
#include "evg/stereo/matcher.hpp"

namespace evg::mapper {

struct RubberSheetParams {
  int cells_x = 8;          ///< field cells across the image
  int cells_y = 6;          ///< field cells down the image
  double memory = 0.5;      ///< weight the earlier views' evidence keeps per view (1: the plain
                            ///< mean over the run; below 1 the field follows a drifting mount)
  double smoothness = 2.0;  ///< weight of each pair of neighbouring cells' difference [samples]
  double ridge = 1e-3;      ///< pull of every cell towards zero [samples]; pins regions far
                            ///< from any sample
  double depth_mode_weight = 1e4;  ///< holds each cell's depth mode at zero [samples]: moving
                                   ///< every camera along its epipolar line from the reference
                                   ///< (an inverse-depth offset) fits any displacements

  /// Throws evg::InputError naming the bad key.
  void validate(const std::string& where = "rubber sheet") const;
};

/// One camera's correction: 2-D offsets at the centres of a cells_x x cells_y grid over its
/// image, bilinear between centres and constant beyond the outer ones. The content that the
/// rig's rectification puts at ideal pixel p + offset(p) belongs at p.
struct RubberSheetField {
  int camera = 0;  ///< rig index
  int width = 0;   ///< image size [px]
  int height = 0;
  int cells_x = 0;
  int cells_y = 0;
  std::vector<Vec2> offset;     ///< per cell, row-major [px]
  std::vector<double> support;  ///< per cell: the (decayed) samples behind it

  [[nodiscard]] Vec2 at(const Vec2& pixel) const;
  [[nodiscard]] Vec2 cell_centre(int cx, int cy) const;
};

/// The fields of every used camera but the reference (the first used one, whose rectification
/// defines where things belong), learned view by view from the fine search's choices.
///
/// A displacement d seen in camera j for a feature of camera i says, across the track (along it
/// the range absorbs it), n . (E_j(p_j) - E_i(p_i)) = n . d, E being each camera's total error
/// and n the track's normal; displacements are measured in images already corrected by the
/// current field F, so each sample adds n . (F_j(p_j) - F_i(p_i)) back. Every view's samples
/// enter normal equations (the earlier views' weighted by `memory`), with smoothness between
/// neighbouring cells and a small ridge, solved for all cells at once: cells with few samples
/// take their neighbours' values, cells far from any the ridge's zero. One motion per cell is
/// invisible to stereo: every camera moved along its epipolar line from the reference in
/// proportion to its epipole (what an error in inverse depth does), which keeps all three
/// cameras consistent; it is held at zero, so the field never trades ranges for consistency.
class RubberSheet {
 public:
  /// `cameras`: rig indices of the used cameras (at least two; the first is the reference).
  RubberSheet(const Rig& rig, const std::vector<int>& cameras, const RubberSheetParams& params);

  /// The correction at `pixel` of slot `slot` (zero for the reference).
  [[nodiscard]] Vec2 offset(std::size_t slot, const Vec2& pixel) const;
  /// Per slot, the field (the reference's stays zero).
  [[nodiscard]] const std::vector<RubberSheetField>& fields() const { return fields_; }
  [[nodiscard]] const std::vector<int>& cameras() const { return cameras_; }
  [[nodiscard]] int views() const { return views_; }
  /// Samples of the last view added, and of all views.
  [[nodiscard]] long last_samples() const { return last_samples_; }
  [[nodiscard]] long total_samples() const { return total_samples_; }

  /// Adds one view's fine-search choices (measured in images corrected by the current field)
  /// and solves for the new field. Entries with from_slot < 0 are skipped.
  void add_view(const std::vector<FineMatch>& matches);

 private:
  [[nodiscard]] int unknown(std::size_t slot, int cell, int component) const;
  void solve();

  std::vector<int> cameras_;
  RubberSheetParams params_;
  std::vector<RubberSheetField> fields_;
  std::vector<std::vector<Vec2>> depth_mode_;  // per slot, per cell: the mode's direction
  std::vector<double> normal_;                 // normal matrix, unknowns x unknowns, row-major
  std::vector<double> rhs_;
  int views_ = 0;
  long last_samples_ = 0;
  long total_samples_ = 0;
};

}  // namespace evg::mapper
