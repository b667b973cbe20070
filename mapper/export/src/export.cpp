#include "evg/export/export.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/image_io.hpp"

namespace evg::mapper {
namespace {

struct PlyPoint {
  float x, y, z;
  std::uint8_t rgb[3];
};

std::vector<PlyPoint> occupied_points(const DenseGrid<float>& grid,
                                      const io::SparseColours* colours, const ExportOptions& o) {
  const GridSpec& spec = grid.spec();
  std::vector<PlyPoint> points;
  std::size_t next = 0;  // colours are sorted by cell: walk them alongside the grid
  for (std::size_t n = 0; n < grid.size(); ++n) {
    if (o.thresholds.classify(grid[n]) != CellClass::kOccupied) continue;
    const Vec3 c = spec.centre(spec.cell_of_linear(n));
    PlyPoint p{float(c.x()), float(c.y()), float(c.z()), {0, 0, 0}};
    std::array<std::uint8_t, 3> rgb = height_colour(c.z(), o);
    if (colours) {
      while (next < colours->cells.size() && colours->cells[next] < n) ++next;
      if (next < colours->cells.size() && colours->cells[next] == n) rgb = colours->rgb[next];
    }
    std::memcpy(p.rgb, rgb.data(), 3);
    points.push_back(p);
  }
  return points;
}

void write_ply_file(const std::string& path, const std::vector<PlyPoint>& points) {
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\ncomment evgrid occupied cells\n"
        << "element vertex " << points.size() << "\n"
        << "property float x\nproperty float y\nproperty float z\n"
        << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
    for (const PlyPoint& p : points) {  // packed 15-byte records (x86-64 is little-endian)
      out.write(reinterpret_cast<const char*>(&p.x), 12);
      out.write(reinterpret_cast<const char*>(p.rgb), 3);
    }
    if (!out.flush()) throw IoError(path, "write failed");
  });
}

}  // namespace

void ExportOptions::validate() const {
  thresholds.validate();
  if (!(colour_height_m > 0)) throw InputError("export", 0, "colour_height_m", "must be positive");
}

std::array<std::uint8_t, 3> height_colour(double z, const ExportOptions& o) {
  const double h = std::clamp((z - o.floor_z) / o.colour_height_m, 0.0, 1.0);
  // Blue -> cyan -> green -> yellow -> red, piecewise linear.
  const double r = std::clamp(2.0 * h - 1.0, 0.0, 1.0) * 2.0;
  const double g = h < 0.5 ? 2.0 * h : 2.0 - 2.0 * h;
  const double b = std::clamp(1.0 - 2.0 * h, 0.0, 1.0);
  auto byte = [](double v) { return std::uint8_t(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); };
  return {byte(r), byte(0.3 + 0.7 * g), byte(b)};
}

std::size_t write_ply(const std::string& path, const DenseGrid<float>& grid,
                      const io::SparseColours* colours, const ExportOptions& options) {
  options.validate();
  if (colours && colours->spec != grid.spec())
    throw ShapeError("colour companion's grid does not match the grid of " + path);
  const std::vector<PlyPoint> points = occupied_points(grid, colours, options);
  write_ply_file(path, points);
  return points.size();
}

std::size_t write_octomap_bt(const std::string& path, const DenseGrid<float>& grid,
                             const ExportOptions& options) {
  options.validate();
  const GridSpec& spec = grid.spec();
  octomap::OcTree tree(spec.cell_size);
  std::size_t occupied = 0;
  for (std::size_t n = 0; n < grid.size(); ++n) {
    const CellClass c = options.thresholds.classify(grid[n]);
    if (c == CellClass::kUnknown || (c == CellClass::kEmpty && !options.bt_free_cells)) continue;
    const Vec3 p = spec.centre(spec.cell_of_linear(n));
    tree.setNodeValue(octomap::point3d(float(p.x()), float(p.y()), float(p.z())), grid[n], true);
    occupied += c == CellClass::kOccupied;
  }
  tree.updateInnerOccupancy();
  io::write_atomically(path, [&](const std::string& tmp) {
    if (!tree.writeBinary(tmp)) throw IoError(path, "OctoMap could not write the file");
  });
  return occupied;
}

ImageU8 plan_view_classes(const DenseGrid<float>& grid, const ExportOptions& options) {
  options.validate();
  const GridSpec& spec = grid.spec();
  const int nx = spec.dims.x(), ny = spec.dims.y(), nz = spec.dims.z();
  ImageU8 image(nx, ny, 3);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      std::array<std::uint8_t, 3> rgb = kPlanUnknown;
      const ColumnCluster cl = largest_cluster(grid, i, j, options.thresholds.occupied);
      if (!cl.empty()) {
        rgb = height_colour(spec.centre(CellIndex(i, j, cl.top)).z(), options);
      } else {
        for (int k = 0; k < nz && rgb == kPlanUnknown; ++k)
          if (options.thresholds.classify(grid.at(CellIndex(i, j, k))) == CellClass::kEmpty)
            rgb = kPlanEmpty;
      }
      std::copy(rgb.begin(), rgb.end(), &image.at(i, ny - 1 - j, 0));  // +y up in the picture
    }
  return image;
}

void write_plan_png(const std::string& path, const DenseGrid<float>& grid,
                    const ExportOptions& options) {
  io::write_png(path, plan_view_classes(grid, options));
}

}  // namespace evg::mapper
