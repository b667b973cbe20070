#include "evg/io/grid_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/read_limits.hpp"

namespace evg::io {
namespace {

constexpr char kGridMagic[8] = {'E', 'V', 'G', 'G', 'R', 'I', 'D', '1'};
constexpr char kColourMagic[8] = {'E', 'V', 'G', 'C', 'O', 'L', 'R', '1'};

#pragma pack(push, 1)
struct Header {  // 80 bytes, little endian
  char magic[8];
  std::uint32_t version;
  std::uint32_t dtype;  // GridDType, or for colours: 1 without variance, 2 with
  std::int32_t dims[3];
  std::uint32_t reserved0;
  double cell_size;
  double origin[3];
  std::uint64_t count;  // payload element count
  std::uint64_t reserved1;
};
#pragma pack(pop)
static_assert(sizeof(Header) == 80, "grid header must be 80 bytes");

Header make_header(const char* magic, const GridSpec& s, std::uint32_t dtype, std::uint64_t count) {
  Header h{};
  std::memcpy(h.magic, magic, 8);
  h.version = kGridFormatVersion;
  h.dtype = dtype;
  for (int a = 0; a < 3; ++a) h.dims[a] = s.dims[a], h.origin[a] = s.origin[a];
  h.cell_size = s.cell_size;
  h.count = count;
  return h;
}

GridSpec spec_of(const Header& h, const std::string& path) {
  GridSpec s;
  for (int a = 0; a < 3; ++a) s.dims[a] = h.dims[a], s.origin[a] = h.origin[a];
  s.cell_size = h.cell_size;
  try {
    s.validate(path);
  } catch (const InputError& e) {
    throw IoError(path, std::string("corrupt header: ") + e.what());
  }
  return s;
}

Header read_header(std::istream& in, const std::string& path, const char* magic) {
  if (!in) throw IoError(path, "cannot open for reading");
  Header h{};
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h))
    throw IoError(path, "truncated: shorter than its 80-byte header");
  if (std::memcmp(h.magic, magic, 8) != 0)
    throw IoError(path, "not an evgrid file of this kind (bad magic)");
  if (h.version != kGridFormatVersion)
    throw IoError(path, "format version " + std::to_string(h.version) + " is not supported (want " +
                            std::to_string(kGridFormatVersion) + ")");
  return h;
}

/// The header's payload against the bytes the file holds and this machine's memory, before
/// anything of that size is allocated (an 80-byte file claiming 2^31 cells is refused at once).
/// `in` stands just after the header.
void check_payload_size(std::istream& in, const std::string& path, std::uint64_t count,
                        std::uint64_t bytes_each, std::uint64_t expected_total) {
  const std::uint64_t after_header = remaining_bytes(in, path);
  check_count_fits_file(path, "cells", count, bytes_each, after_header);
  if (after_header > expected_total)
    throw IoError(path, std::to_string(after_header - expected_total) +
                            " trailing bytes after the " + std::to_string(count) +
                            " cells the header says");
  if (after_header < expected_total)
    throw IoError(path, "truncated: the header says " + std::to_string(count) + " cells (" +
                            std::to_string(expected_total) + " bytes) but the file holds " +
                            std::to_string(after_header) + " bytes after its header");
  check_fits_in_memory(path, "cells", expected_total);
}

/// Evidence is finite log-odds: a NaN or infinite cell is corrupt, named by its index and value.
void check_finite(const std::string& path, const DenseGrid<float>& g) {
  const float* v = g.data();
  for (std::size_t n = 0; n < g.size(); ++n)
    if (!std::isfinite(v[n])) {
      const auto& d = g.spec().dims;
      const std::size_t i = n % d.x(), j = (n / d.x()) % d.y(),
                        k = n / (std::size_t(d.x()) * d.y());
      throw InputError(
          path, 0,
          "cell (" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) + ")",
          "log-odds " + std::to_string(v[n]) + " is not finite");
    }
}
template <class T>
void check_finite(const std::string&, const DenseGrid<T>&) {}

void read_payload(std::istream& in, const std::string& path, void* dst, std::size_t bytes) {
  if (!in.read(static_cast<char*>(dst), std::streamsize(bytes)))
    throw IoError(path, "truncated: payload shorter than the header says");
  if (in.peek() != std::char_traits<char>::eof())
    throw IoError(path, "trailing bytes after the payload");
}

template <class T>
void write_dense(const std::string& path, const DenseGrid<T>& g, GridDType dtype) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    const Header h = make_header(kGridMagic, g.spec(), std::uint32_t(dtype), g.size());
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    out.write(reinterpret_cast<const char*>(g.data()), std::streamsize(g.size() * sizeof(T)));
    if (!out.flush()) throw IoError(path, std::string("write failed: ") + std::strerror(errno));
  });
}

template <class T>
DenseGrid<T> read_dense(std::istream& in, const std::string& path, GridDType want) {
  const Header h = read_header(in, path, kGridMagic);
  if (h.dtype != std::uint32_t(want))
    throw IoError(path, "cell type " + std::to_string(h.dtype) + " where " +
                            std::to_string(std::uint32_t(want)) + " was expected");
  const GridSpec s = spec_of(h, path);
  if (h.count != s.cell_count()) throw IoError(path, "cell count does not match the dimensions");
  check_payload_size(in, path, h.count, sizeof(T), h.count * sizeof(T));
  DenseGrid<T> g(s);
  read_payload(in, path, g.data(), g.size() * sizeof(T));
  check_finite(path, g);
  return g;
}

}  // namespace

void write_grid(const std::string& path, const DenseGrid<float>& g) {
  write_dense(path, g, GridDType::kFloat32);
}
void write_grid(const std::string& path, const DenseGrid<std::uint8_t>& g) {
  write_dense(path, g, GridDType::kUInt8);
}

GridFileInfo read_grid_info(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return read_grid_info_from(in, path);
}

GridFileInfo read_grid_info_from(std::istream& in, const std::string& path) {
  const Header h = read_header(in, path, kGridMagic);
  GridFileInfo info;
  info.spec = spec_of(h, path);
  if (h.dtype != 1 && h.dtype != 2)
    throw IoError(path, "unknown cell type " + std::to_string(h.dtype));
  info.dtype = GridDType(h.dtype);
  info.version = h.version;
  return info;
}

DenseGrid<float> read_grid_f32(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return read_grid_f32_from(in, path);
}
DenseGrid<std::uint8_t> read_grid_u8(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return read_grid_u8_from(in, path);
}
DenseGrid<float> read_grid_f32_from(std::istream& in, const std::string& name) {
  return read_dense<float>(in, name, GridDType::kFloat32);
}
DenseGrid<std::uint8_t> read_grid_u8_from(std::istream& in, const std::string& name) {
  return read_dense<std::uint8_t>(in, name, GridDType::kUInt8);
}

std::string colour_companion_path(const std::string& grid_path) {
  const bool evg = grid_path.size() >= 4 && grid_path.compare(grid_path.size() - 4, 4, ".evg") == 0;
  return (evg ? grid_path.substr(0, grid_path.size() - 4) : grid_path) + ".colour.evc";
}

void write_colours(const std::string& path, const SparseColours& c) {
  if (c.rgb.size() != c.cells.size() ||
      (!c.variance.empty() && c.variance.size() != c.cells.size()))
    throw ShapeError(path + ": colour arrays of different lengths");
  if (!std::is_sorted(c.cells.begin(), c.cells.end()))
    throw ShapeError(path + ": colour cells must be sorted by index");
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    const std::uint32_t kind = c.variance.empty() ? 1 : 2;
    const Header h = make_header(kColourMagic, c.spec, kind, c.cells.size());
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    out.write(reinterpret_cast<const char*>(c.cells.data()), std::streamsize(c.cells.size() * 4));
    out.write(reinterpret_cast<const char*>(c.rgb.data()), std::streamsize(c.rgb.size() * 3));
    if (kind == 2)
      out.write(reinterpret_cast<const char*>(c.variance.data()),
                std::streamsize(c.variance.size() * 4));
    if (!out.flush()) throw IoError(path, std::string("write failed: ") + std::strerror(errno));
  });
}

SparseColours read_colours(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return read_colours_from(in, path);
}

SparseColours read_colours_from(std::istream& in, const std::string& path) {
  const Header h = read_header(in, path, kColourMagic);
  SparseColours c;
  c.spec = spec_of(h, path);
  if (h.dtype != 1 && h.dtype != 2) throw IoError(path, "unknown colour kind");
  if (h.count > c.spec.cell_count()) throw IoError(path, "more colours than cells");
  const std::uint64_t each = h.dtype == 2 ? 11 : 7;  // index, rgb[, variance]
  check_payload_size(in, path, h.count, each, h.count * each);
  c.cells.resize(h.count);
  c.rgb.resize(h.count);
  if (!in.read(reinterpret_cast<char*>(c.cells.data()), std::streamsize(h.count * 4)) ||
      !in.read(reinterpret_cast<char*>(c.rgb.data()), std::streamsize(h.count * 3)))
    throw IoError(path, "truncated colour payload");
  if (h.dtype == 2) {
    c.variance.resize(h.count);
    read_payload(in, path, c.variance.data(), h.count * 4);
  } else if (in.peek() != std::char_traits<char>::eof()) {
    throw IoError(path, "trailing bytes after the payload");
  }
  for (std::size_t i = 0; i < c.cells.size(); ++i)
    if (c.cells[i] >= c.spec.cell_count() || (i && c.cells[i] <= c.cells[i - 1]))
      throw IoError(path, "colour cell indices out of range or not increasing");
  return c;
}

}  // namespace evg::io
