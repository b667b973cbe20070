#pragma once
// What `evgrid view` shows, prepared for its browser page (docs/viewer.md): the cells of a
// run's grid as compact arrays (index, colour, truth verdict), the rig's stops and images,
// and a scene.json describing them, written into one folder beside the bundled page.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/io/grid_io.hpp"

namespace evg::viewer {

/// The files of a run folder that the page can show; an empty path means "not in this run".
struct RunFiles {
  std::string run_dir;
  std::string dataset_dir;   ///< RUN/dataset (or RUN itself when it is a data set)
  std::string grid_path;     ///< RUN/map.evg, else the one float grid (.evg) in RUN
  std::string colours_path;  ///< the grid's colour companion (map.colour.evc)
  std::string truth_path;    ///< the data set's truth occupancy (truth/occupancy.evg)
  std::string scores_path;   ///< RUN/scores.json (evgrid score --json)
};

/// Finds what RUN holds. Throws InputError (key "RUN") when RUN is no folder or holds neither
/// a grid nor a data set.
[[nodiscard]] RunFiles find_run_files(const std::string& run_dir);

/// Per-cell flags byte of cells.bin: the verdict of evg::metrics (CellVerdict, 0..6) in the
/// low three bits, kNoTruth there when the run has no truth.
inline constexpr std::uint8_t kVerdictMask = 0x07;
inline constexpr std::uint8_t kNoTruth = 7;
inline constexpr std::uint8_t kFlagColoured = 0x40;  ///< rgb is the grid's colour
inline constexpr std::uint8_t kFlagOccupied = 0x80;  ///< the grid calls the cell occupied

/// The cells the page draws: first every cell the grid calls occupied, then (with truth) the
/// truly occupied observed cells it missed or called free, each part in linear cell order.
struct ViewCells {
  GridSpec spec;
  std::vector<std::array<std::uint16_t, 3>> ijk;
  std::vector<std::array<std::uint8_t, 3>> rgb;  ///< grid colour, else 0 0 0
  std::vector<std::uint8_t> flags;
  std::size_t occupied = 0;  ///< cells called occupied (the first ones)
  [[nodiscard]] std::size_t size() const { return ijk.size(); }
};

/// Selects and describes the cells to draw. colours and truth may be null; when given they
/// must share the grid's GridSpec (ShapeError otherwise).
[[nodiscard]] ViewCells collect_cells(const DenseGrid<float>& grid,
                                      const io::SparseColours* colours,
                                      const DenseGrid<std::uint8_t>* truth,
                                      const Thresholds& thresholds);

/// cells.bin: count x uint16[3] (i, j, k), then count x uint8[3] (rgb), then count x uint8
/// (flags), little endian, nothing else (the count and offsets are in scene.json).
[[nodiscard]] std::vector<std::uint8_t> encode_cells(const ViewCells& cells);

struct ExportOptions {
  Thresholds thresholds;
  std::string web_dir;      ///< the bundled page (index.html, viewer.js, viewer.css)
  bool copy_images = true;  ///< copy the views' plain images (else a server maps them)
};

struct ExportSummary {
  std::size_t cells = 0;     ///< drawn in truth mode
  std::size_t occupied = 0;  ///< drawn in colour mode
  std::size_t stops = 0;
  std::vector<std::string> images;  ///< view images the page links, relative to the data set
  std::vector<std::string> notes;   ///< what the run lacks or what was left out, and why
};

/// Writes the page and its data into out_dir (built under out_dir.partial, then swapped in):
/// the web files, data/scene.json, data/cells.bin, data/scores.json (when the run has one)
/// and, with copy_images, dataset/images/... Throws IoError, InputError, ShapeError.
ExportSummary export_viewer(const RunFiles& run, const std::string& out_dir,
                            const ExportOptions& options);

}  // namespace evg::viewer
