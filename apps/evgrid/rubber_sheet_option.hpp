#pragma once
// The rubber-sheet options that every command running stereo over a run shares (--rubber-sheet,
// --rubber-sheet-out, the field's cells and memory), and the field file they write.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "evg/stereo/rubber_sheet.hpp"
#include "evg/stereo/stereo_params.hpp"

namespace evg::app {

struct RubberSheetArgs {
  bool on = false;
  std::string out;  ///< field file (JSON) to write; implies on
  std::string cells = "8x6";
  mapper::RubberSheetParams params;
  CLI::Option* fine_radius = nullptr;  ///< the command's --fine-radius, if it has one

  [[nodiscard]] bool enabled() const { return on || !out.empty(); }
  /// The sheet's parameters (cells parsed); throws evg::InputError naming the option.
  [[nodiscard]] mapper::RubberSheetParams sheet_params() const;
  /// With the sheet the fine search shrinks to 1 px unless --fine-radius was given.
  void adjust(mapper::StereoParams& stereo) const;
};

void add_rubber_sheet_options(CLI::App& sub, RubberSheetArgs& a);

/// The field after each view, as the field file's history holds it.
struct RubberSheetHistory {
  struct Entry {
    std::string view_id;
    long samples = 0;
    std::vector<std::vector<Vec2>> offsets;  ///< per slot, per cell [px]
  };
  std::vector<Entry> entries;
  void record(const mapper::RubberSheet& sheet, const std::string& view_id);
};

/// Writes the final field per camera and its history (JSON, scripts/plot-rubber-sheet reads it).
void write_rubber_sheet(const std::string& path, const std::string& dataset,
                        const mapper::RubberSheet& sheet, const RubberSheetHistory& history,
                        const Rig& rig);

/// Prints each non-reference camera's field in one line (mean and largest offset).
void print_rubber_sheet(const mapper::RubberSheet& sheet, const Rig& rig);

}  // namespace evg::app
