#include "evg/metrics/score_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>

#include "evg/core/error.hpp"
#include "evg/core/text.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/image_io.hpp"

namespace evg::metrics {
namespace {

constexpr std::array<Rgb8, kVerdictCount> kColours = {{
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

constexpr std::array<Rgb8, kTraversableVerdictCount> kTraversableColours = {{
    {230, 25, 25},  // false traversable: red, as false free
    {255, 165, 0},  // truly traversable, not called: orange, as missed
    {40, 190, 70},  // truly traversable and called: green
    {70, 70, 70},   // not traversable: dark grey
    {0, 0, 0},      // unseen: black, as unobserved
}};
constexpr const char* kTraversableNames[kTraversableVerdictCount] = {
    "false traversable", "traversable, not called", "traversable, called", "not traversable",
    "unseen"};

/// Paints the nx x ny verdict map (index i + nx j) as a picture with y up, verdict v in
/// palette[v].
template <class Verdict>
ImageU8 paint(const std::vector<Verdict>& verdicts, int nx, int ny, int scale,
              const Rgb8* palette) {
  ImageU8 image(nx * scale, ny * scale, 3);
  for (int y = 0; y < image.height; ++y) {
    const int j = ny - 1 - y / scale;
    for (int x = 0; x < image.width; ++x) {
      const Rgb8& rgb = palette[int(verdicts[std::size_t(x / scale) + std::size_t(nx) * j])];
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = rgb[c];
    }
  }
  return image;
}

/// A picture's colour key: one row per colour (a framed swatch and its name, most severe
/// first).
struct Key {
  std::string title;  ///< what the picture shows
  const Rgb8* colours;
  const char* const* names;
  int count;
};

Key cell_key(std::string title) {
  return {std::move(title), kColours.data(), kNames, kVerdictCount};
}

/// `map` under its key, the canvas widened where the names need it. The map keeps the bottom
/// left corner, so pixel (x, height - 1 - y) still shows cell row y at scale 1.
ImageU8 with_key(const ImageU8& map, const Key& key) {
  constexpr int kMargin = 3, kRow = 11, kSwatch = 9, kGap = 4;
  constexpr Rgb8 kBackground = {200, 200, 200}, kInk = {0, 0, 0};
  int key_width = 2 * kMargin + text_width(key.title);
  for (int v = 0; v < key.count; ++v)
    key_width = std::max(key_width, 2 * kMargin + kSwatch + kGap + text_width(key.names[v]));
  const int key_height = 2 * kMargin + (key.count + 1) * kRow;
  ImageU8 out(std::max(map.width, key_width), key_height + map.height, 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = kBackground[std::size_t(c)];
  draw_text(out, kMargin, kMargin + 1, key.title, 1, kInk);
  for (int v = 0; v < key.count; ++v) {
    const int top = kMargin + (v + 1) * kRow;
    for (int y = 0; y < kSwatch; ++y)
      for (int x = 0; x < kSwatch; ++x) {
        const bool frame = x == 0 || y == 0 || x == kSwatch - 1 || y == kSwatch - 1;
        for (int c = 0; c < 3; ++c)
          out.at(kMargin + x, top + y, c) = frame ? kInk[std::size_t(c)] : key.colours[v][c];
      }
    draw_text(out, kMargin + kSwatch + kGap, top + 1, key.names[v], 1, kInk);
  }
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, key_height + y, c) = map.at(x, y, c);
  return out;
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

/// One picture's key: a title line, "R G B  name" per colour, most severe first, a note.
void write_key_section(std::ostream& out, const char* title, const Rgb8* colours,
                       const char* const* names, int count, const char* note) {
  out << "# " << title << ": colour key (R G B), most severe first\n";
  for (int v = 0; v < count; ++v)
    out << int(colours[v][0]) << " " << int(colours[v][1]) << " " << int(colours[v][2]) << "  "
        << names[v] << "\n";
  out << "# " << note << "\n";
}

void write_key(const std::string& path, bool with_traversable) {
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    write_key_section(out, "evgrid score pictures", kColours.data(), kNames, kVerdictCount,
                      "plan.png: most severe cell of each column; slices: one z layer. x right, "
                      "y up.");
    if (with_traversable)
      write_key_section(out, "traversable.png", kTraversableColours.data(), kTraversableNames,
                        kTraversableVerdictCount,
                        "the robot's footprint column at each column's centre (docs/metrics.md). "
                        "x right, y up.");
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
  return paint(worst, nx, ny, params.pixels_per_cell, kColours.data());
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
  return paint(v, nx, ny, pixels_per_cell, kColours.data());
}

std::array<std::uint8_t, 3> traversable_colour(TraversableVerdict v) {
  return kTraversableColours[int(v)];
}
const char* traversable_verdict_name(TraversableVerdict v) { return kTraversableNames[int(v)]; }

ImageU8 traversable_picture(const TraversableScore& t, const GridSpec& spec, int pixels_per_cell) {
  const int nx = spec.dims.x(), ny = spec.dims.y();
  if (t.plan.size() != std::size_t(nx) * ny)
    throw ShapeError("traversable picture: the plan does not match the grid's columns");
  return paint(t.plan, nx, ny, pixels_per_cell, kTraversableColours.data());
}

std::vector<std::string> write_score_pictures(const std::string& dir,
                                              const DenseGrid<std::uint8_t>& classes,
                                              const DenseGrid<std::uint8_t>& truth, double floor_z,
                                              const PictureParams& params,
                                              const TraversableScore* traversable) {
  params.validate();
  // Render everything first so a bad slice height fails before any file is touched.
  std::vector<std::pair<std::string, ImageU8>> pictures;
  // Each file carries its key above the map (key.txt repeats them as numbers).
  char title[96];
  std::snprintf(title, sizeof title, "plan: worst cell %.2f-%.2f m up", params.plan_min_height_m,
                params.plan_max_height_m);
  pictures.emplace_back("plan.png",
                        with_key(plan_picture(classes, truth, floor_z, params), cell_key(title)));
  for (double h : params.slice_heights_m) {
    std::snprintf(title, sizeof title, "slice %.2f m up", h);
    pictures.emplace_back(
        slice_name(h), with_key(slice_picture(classes, truth, floor_z, h, params.pixels_per_cell),
                                cell_key(title)));
  }
  if (traversable) {
    std::snprintf(title, sizeof title, "robot %.2f m tall, radius %.2f m",
                  traversable->robot.height_m, traversable->robot.radius_m);
    pictures.emplace_back(
        "traversable.png",
        with_key(traversable_picture(*traversable, classes.spec(), params.pixels_per_cell),
                 {title, kTraversableColours.data(), kTraversableNames, kTraversableVerdictCount}));
  }
  io::StagingDir staging(dir);
  std::vector<std::string> written;
  for (const auto& [name, image] : pictures) {
    io::write_png(staging.path() + "/" + name, image);
    written.push_back(dir + "/" + name);
  }
  write_key(staging.path() + "/key.txt", traversable != nullptr);
  written.push_back(dir + "/key.txt");
  staging.commit();
  return written;
}

}  // namespace evg::metrics
