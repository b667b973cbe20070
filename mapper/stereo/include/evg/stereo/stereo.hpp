#pragma once
// The stereo front end: one view's textured images and the reported calibration in, ranged
// features with their whole match curves out (docs/stereo.md).
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "evg/core/match_curve.hpp"
#include "evg/core/progress.hpp"
#include "evg/io/dataset.hpp"
#include "evg/stereo/interest.hpp"
#include "evg/stereo/matcher.hpp"
#include "evg/stereo/rectify.hpp"
#include "evg/stereo/rubber_sheet.hpp"
#include "evg/stereo/stereo_params.hpp"

namespace evg::mapper {

/// Built once per rig: remap tables, sector maps and window; then ranges views.
class StereoRanger {
 public:
  /// Throws evg::InputError for bad parameters or a rig with fewer than two used cameras.
  StereoRanger(const Rig& rig, const StereoParams& params);

  /// Ranges view `view_index` of the data set from its textured images (never the truth).
  [[nodiscard]] ViewRanges range_view(const io::Dataset& dataset, std::size_t view_index) const;
  /// Ranges one view given its raw images (one per rig camera, unused ones may be empty).
  [[nodiscard]] ViewRanges range_images(const std::vector<ImageU8>& raw, const Pose& T_world_rig,
                                        const std::string& view_id) const;

  /// With the rubber sheet: rectifies through `sheet`'s current field, ranges, then adds the
  /// view's fine-search choices to the sheet (views must come in run order). The features'
  /// pixels are in the rig's own rectification (the correction undone), their rays corrected.
  [[nodiscard]] ViewRanges range_images(const std::vector<ImageU8>& raw, const Pose& T_world_rig,
                                        const std::string& view_id, RubberSheet& sheet) const;
  [[nodiscard]] ViewRanges range_view(const io::Dataset& dataset, std::size_t view_index,
                                      RubberSheet& sheet) const;
  /// An empty rubber sheet for this ranger's cameras (the first is the reference).
  [[nodiscard]] RubberSheet make_rubber_sheet(const RubberSheetParams& params) const;

  /// The view ready to match (rectified images and means), for benchmarks and pictures.
  [[nodiscard]] MatchView prepare(const std::vector<ImageU8>& raw, const Pose& T_world_rig) const;
  /// Interest points of a prepared view and their match curves (range_images without I/O).
  [[nodiscard]] std::vector<RangedFeature> match(const MatchView& view) const;
  [[nodiscard]] const SectorMaps& sectors() const { return sectors_; }
  [[nodiscard]] const Rectifier& rectifier() const { return rectifier_; }
  [[nodiscard]] const MatchSetup& setup() const { return setup_; }
  [[nodiscard]] const std::vector<int>& cameras() const { return sectors_.cameras; }

 private:
  Rectifier rectifier_;
  MatchSetup setup_;
  SectorMaps sectors_;
};

/// Reads view `view_index`'s textured images (one per rig camera), colour-corrected by the data
/// set's `colour_gamma` when it has them. Throws evg::IoError.
[[nodiscard]] std::vector<ImageU8> read_textured_images(const io::Dataset& dataset,
                                                        std::size_t view_index,
                                                        const std::vector<int>& cameras);

/// One-shot convenience: builds a StereoRanger for the data set's rig and ranges one view.
[[nodiscard]] ViewRanges range_view(const io::Dataset& dataset, std::size_t view_index,
                                    const StereoParams& params);

}  // namespace evg::mapper
