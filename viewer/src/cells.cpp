#include <cstring>

#include "evg/core/error.hpp"
#include "evg/metrics/score_pictures.hpp"
#include "evg/viewer/viewer.hpp"

namespace evg::viewer {
namespace {

void require_shape(const GridSpec& grid, const GridSpec& other, const char* what) {
  if (grid != other)
    throw ShapeError(std::string("viewer: the grid and its ") + what + " differ in shape");
}

void append(ViewCells& out, const GridSpec& s, std::size_t n, std::uint8_t flags,
            const std::array<std::uint8_t, 3>& rgb) {
  const CellIndex c = s.cell_of_linear(n);
  out.ijk.push_back({std::uint16_t(c.x()), std::uint16_t(c.y()), std::uint16_t(c.z())});
  out.rgb.push_back(rgb);
  out.flags.push_back(flags);
}

}  // namespace

ViewCells collect_cells(const DenseGrid<float>& grid, const io::SparseColours* colours,
                        const DenseGrid<std::uint8_t>* truth, const Thresholds& thresholds) {
  thresholds.validate();
  const GridSpec& s = grid.spec();
  if (colours) require_shape(s, colours->spec, "colours");
  if (truth) require_shape(s, truth->spec(), "truth");
  // The page stores cell indices as uint16; GridSpec allows up to 4096 per axis.
  ViewCells out;
  out.spec = s;
  auto verdict_bits = [&](std::size_t n, CellClass c) {
    if (!truth) return kNoTruth;
    return std::uint8_t(metrics::verdict_of(std::uint8_t(c), (*truth)[n]));
  };
  // Colour mode: the occupied cells, with the grid's colour where it has one (the colour
  // file lists cells in increasing order, so one forward walk pairs them).
  std::size_t next_colour = 0;
  for (std::size_t n = 0; n < grid.size(); ++n) {
    const CellClass c = thresholds.classify(grid[n]);
    if (c != CellClass::kOccupied) continue;
    std::array<std::uint8_t, 3> rgb{0, 0, 0};
    std::uint8_t flags = kFlagOccupied | verdict_bits(n, c);
    if (colours) {
      while (next_colour < colours->cells.size() && colours->cells[next_colour] < n) ++next_colour;
      if (next_colour < colours->cells.size() && colours->cells[next_colour] == n) {
        rgb = colours->rgb[next_colour];
        flags |= kFlagColoured;
      }
    }
    append(out, s, n, flags, rgb);
  }
  out.occupied = out.size();
  // Truth mode adds what the grid should have called occupied: missed and false free cells.
  if (truth)
    for (std::size_t n = 0; n < grid.size(); ++n) {
      const CellClass c = thresholds.classify(grid[n]);
      if (c == CellClass::kOccupied) continue;
      const std::uint8_t v = verdict_bits(n, c);
      if (v == std::uint8_t(metrics::CellVerdict::kMissed) ||
          v == std::uint8_t(metrics::CellVerdict::kFalseFree))
        append(out, s, n, v, {0, 0, 0});
    }
  return out;
}

std::vector<std::uint8_t> encode_cells(const ViewCells& cells) {
  const std::size_t n = cells.size();
  std::vector<std::uint8_t> bytes(n * 10);
  std::uint8_t* p = bytes.data();
  for (const auto& c : cells.ijk)
    for (std::uint16_t v : c) {
      *p++ = std::uint8_t(v & 0xff);  // little endian, whatever the host
      *p++ = std::uint8_t(v >> 8);
    }
  for (const auto& c : cells.rgb) p = std::copy(c.begin(), c.end(), p);
  std::memcpy(p, cells.flags.data(), n);
  return bytes;
}

}  // namespace evg::viewer
