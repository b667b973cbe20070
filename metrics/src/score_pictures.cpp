#include "evg/metrics/score_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/image_io.hpp"

namespace evg::metrics {
namespace {

constexpr std::array<std::array<std::uint8_t, 3>, kVerdictCount> kColours = {{
    {230, 25, 25},    // false free: red
    {255, 165, 0},    // missed: orange
    {30, 120, 255},   // false occupied: blue
    {235, 235, 235},  // true occupied: near white
    {110, 110, 110},  // unknown free: mid grey
    {45, 45, 45},     // true empty: dark grey
    {0, 0, 0},        // unobserved: black
}};
constexpr const char* kNames[kVerdictCount] = {"false free",    "missed",       "false occupied",
                                               "true occupied", "unknown free", "true empty",
                                               "unobserved"};

/// Paints the nx x ny verdict map (index i + nx j) as a picture with y up.
ImageU8 paint(const std::vector<CellVerdict>& verdicts, int nx, int ny, int scale) {
  ImageU8 image(nx * scale, ny * scale, 3);
  for (int y = 0; y < image.height; ++y) {
    const int j = ny - 1 - y / scale;
    for (int x = 0; x < image.width; ++x) {
      const auto& rgb = kColours[int(verdicts[std::size_t(x / scale) + std::size_t(nx) * j])];
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = rgb[c];
    }
  }
  return image;
}

int layer_of(const GridSpec& s, double floor_z, double height_m) {
  return int(std::floor((floor_z + height_m - s.origin.z()) / s.cell_size));
}

void require_same_shape(const DenseGrid<std::uint8_t>& a, const DenseGrid<std::uint8_t>& b) {
  if (a.spec() != b.spec()) throw ShapeError("pictures: the grid and the truth differ in shape");
}

std::string slice_name(double height_m) {
  char name[64];
  std::snprintf(name, sizeof name, "slice_%.2fm.png", height_m);
  return name;
}

void write_key(const std::string& path) {
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << "# evgrid score pictures: colour key (R G B), most severe first\n";
    for (int v = 0; v < kVerdictCount; ++v)
      out << int(kColours[v][0]) << " " << int(kColours[v][1]) << " " << int(kColours[v][2]) << "  "
          << kNames[v] << "\n";
    out << "# plan.png: most severe cell of each column; slices: one z layer. x right, y up.\n";
    if (!out.flush()) throw IoError(path, "write failed");
  });
}

}  // namespace

CellVerdict verdict_of(std::uint8_t cell_class, std::uint8_t truth_flags) {
  if (!(truth_flags & kTruthObserved)) return CellVerdict::kUnobserved;
  const auto c = CellClass(cell_class);
  if (truth_flags & kTruthOccupied)
    return c == CellClass::kOccupied
               ? CellVerdict::kTrueOccupied
               : (c == CellClass::kEmpty ? CellVerdict::kFalseFree : CellVerdict::kMissed);
  return c == CellClass::kOccupied
             ? CellVerdict::kFalseOccupied
             : (c == CellClass::kEmpty ? CellVerdict::kTrueEmpty : CellVerdict::kUnknownFree);
}

std::array<std::uint8_t, 3> verdict_colour(CellVerdict v) { return kColours[int(v)]; }
const char* verdict_name(CellVerdict v) { return kNames[int(v)]; }

void PictureParams::validate() const {
  if (!(plan_min_height_m < plan_max_height_m))
    throw InputError("pictures", 0, "plan_min_height_m", "must be below plan_max_height_m");
  if (pixels_per_cell < 1 || pixels_per_cell > 16)
    throw InputError("pictures", 0, "pixels_per_cell", "must be 1..16");
  for (double h : slice_heights_m)
    if (!std::isfinite(h)) throw InputError("--slices", 0, "height", "must be finite");
}

ImageU8 plan_picture(const DenseGrid<std::uint8_t>& classes, const DenseGrid<std::uint8_t>& truth,
                     double floor_z, const PictureParams& params) {
  params.validate();
  require_same_shape(classes, truth);
  const GridSpec& s = classes.spec();
  const int nx = s.dims.x(), ny = s.dims.y();
  std::vector<CellVerdict> worst(std::size_t(nx) * ny, CellVerdict::kUnobserved);
  for (int k = 0; k < s.dims.z(); ++k) {
    // Layers by their centre's height, as the height bands count them.
    const double h = s.origin.z() + (k + 0.5) * s.cell_size - floor_z;
    if (h < params.plan_min_height_m || h >= params.plan_max_height_m) continue;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t n = s.linear(CellIndex(i, j, k));
        CellVerdict& w = worst[std::size_t(i) + std::size_t(nx) * j];
        w = std::min(w, verdict_of(classes[n], truth[n]));
      }
  }
  return paint(worst, nx, ny, params.pixels_per_cell);
}

ImageU8 slice_picture(const DenseGrid<std::uint8_t>& classes, const DenseGrid<std::uint8_t>& truth,
                      double floor_z, double height_m, int pixels_per_cell) {
  require_same_shape(classes, truth);
  const GridSpec& s = classes.spec();
  const int k = layer_of(s, floor_z, height_m);
  if (k < 0 || k >= s.dims.z())
    throw InputError("--slices", 0, std::to_string(height_m),
                     "height above the floor is outside the grid");
  const int nx = s.dims.x(), ny = s.dims.y();
  std::vector<CellVerdict> v(std::size_t(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t n = s.linear(CellIndex(i, j, k));
      v[std::size_t(i) + std::size_t(nx) * j] = verdict_of(classes[n], truth[n]);
    }
  return paint(v, nx, ny, pixels_per_cell);
}

std::vector<std::string> write_score_pictures(const std::string& dir,
                                              const DenseGrid<std::uint8_t>& classes,
                                              const DenseGrid<std::uint8_t>& truth, double floor_z,
                                              const PictureParams& params) {
  params.validate();
  // Render everything first so a bad slice height fails before any file is touched.
  std::vector<std::pair<std::string, ImageU8>> pictures;
  pictures.emplace_back("plan.png", plan_picture(classes, truth, floor_z, params));
  for (double h : params.slice_heights_m)
    pictures.emplace_back(slice_name(h),
                          slice_picture(classes, truth, floor_z, h, params.pixels_per_cell));
  io::StagingDir staging(dir);
  std::vector<std::string> written;
  for (const auto& [name, image] : pictures) {
    io::write_png(staging.path() + "/" + name, image);
    written.push_back(dir + "/" + name);
  }
  write_key(staging.path() + "/key.txt");
  written.push_back(dir + "/key.txt");
  staging.commit();
  return written;
}

}  // namespace evg::metrics
