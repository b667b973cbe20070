#pragma once
// The evgrid binary grid format (docs/grid-format.md): an 80-byte little-endian header, then
// the cells x fastest. Sparse per-cell colours live in a companion format.
#include <array>
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"

namespace evg::io {

inline constexpr std::uint32_t kGridFormatVersion = 1;

enum class GridDType : std::uint32_t { kUInt8 = 1, kFloat32 = 2 };

struct GridFileInfo {
  GridSpec spec;
  GridDType dtype = GridDType::kFloat32;
  std::uint32_t version = kGridFormatVersion;
};

void write_grid(const std::string& path, const DenseGrid<float>& grid);
void write_grid(const std::string& path, const DenseGrid<std::uint8_t>& grid);
/// Header only; throws evg::IoError on a bad magic, version, or a size that does not match.
GridFileInfo read_grid_info(const std::string& path);
DenseGrid<float> read_grid_f32(const std::string& path);
DenseGrid<std::uint8_t> read_grid_u8(const std::string& path);
/// The same readers on a grid file's bytes in a seekable stream (an open file, or memory for
/// the fuzzers); `name` is what errors name. The path readers open the file and call these.
GridFileInfo read_grid_info_from(std::istream& in, const std::string& name);
DenseGrid<float> read_grid_f32_from(std::istream& in, const std::string& name);
DenseGrid<std::uint8_t> read_grid_u8_from(std::istream& in, const std::string& name);

/// Colours of some cells of a grid, sorted by linear cell index (unique).
struct SparseColours {
  GridSpec spec;
  std::vector<std::uint32_t> cells;
  std::vector<std::array<std::uint8_t, 3>> rgb;  ///< sRGB-free linear 8-bit colour
  std::vector<float> variance;                   ///< optional: per-cell colour variance
};

/// The colour companion of a grid file: `map.evg` -> `map.colour.evc`; a name without the
/// `.evg` ending gets `.colour.evc` appended (docs/grid-format.md).
[[nodiscard]] std::string colour_companion_path(const std::string& grid_path);

void write_colours(const std::string& path, const SparseColours& colours);
SparseColours read_colours(const std::string& path);
SparseColours read_colours_from(std::istream& in, const std::string& name);

}  // namespace evg::io
