#include "evg/io/ranges_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <unordered_set>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/calibration_io.hpp"
#include "evg/io/read_limits.hpp"

namespace evg::io {
namespace {

constexpr char kMagic[8] = {'E', 'V', 'G', 'R', 'N', 'G', 'E', '\n'};
constexpr std::uint32_t kMaxCount = 100000000;

std::uint16_t to_bfloat16(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, 4);
  if (std::isnan(x)) return 0x7FC0;
  bits += 0x7FFF + ((bits >> 16) & 1);  // round to nearest even
  return std::uint16_t(bits >> 16);
}

float from_bfloat16(std::uint16_t h) {
  const std::uint32_t bits = std::uint32_t(h) << 16;
  float x;
  std::memcpy(&x, &bits, 4);
  return x;
}

std::uint16_t range_code(float r, double max_range_m) {
  return std::uint16_t(std::clamp(std::lround(r / max_range_m * 65535.0), 0L, 65535L));
}

class Writer {
 public:
  explicit Writer(std::ofstream& out) : out_(out) {}
  template <class T>
  void put(const T& v) {
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put_string(const std::string& s) {
    put(std::uint32_t(s.size()));
    out_.write(s.data(), std::streamsize(s.size()));
  }

 private:
  std::ofstream& out_;
};

/// Reads the file front to back, knowing how many bytes are left: every count is checked
/// against them (each item's smallest encoding) before anything of that size is allocated.
class Reader {
 public:
  Reader(std::istream& in, std::string path, std::uint64_t remaining)
      : in_(in), path_(std::move(path)), remaining_(remaining) {}
  template <class T>
  T get() {
    T v;
    if (remaining_ < sizeof(T) || !in_.read(reinterpret_cast<char*>(&v), sizeof(T)))
      throw IoError(path_, "truncated ranges file");
    remaining_ -= sizeof(T);
    return v;
  }
  /// A count of items of at least `min_bytes_each` bytes that must still be in the file.
  std::uint32_t count(const char* what, std::uint64_t min_bytes_each) {
    const auto n = get<std::uint32_t>();
    if (n > kMaxCount)
      throw IoError(path_, std::string("corrupt ranges file: ") + std::to_string(n) + " " + what +
                               " (at most " + std::to_string(kMaxCount) + ")");
    check_count_fits_file(path_, what, n, min_bytes_each, remaining_);
    return n;
  }
  std::string get_string() {
    std::string s(count("string bytes", 1), '\0');
    if (!in_.read(s.data(), std::streamsize(s.size())))
      throw IoError(path_, "truncated ranges file");
    remaining_ -= s.size();
    return s;
  }
  const std::string& path() const { return path_; }

 private:
  std::istream& in_;
  std::string path_;
  std::uint64_t remaining_;
};

// The smallest encodings (docs/stereo.md, "Ranges file"): a view is its id's length and its
// feature count; a feature its camera, pixel, origin, direction, best index and count; a
// hypothesis a 16-bit range and a 16-bit cost.
constexpr std::uint64_t kMinViewBytes = 4 + 4;
constexpr std::uint64_t kMinFeatureBytes = 4 + 2 * 4 + 3 * 8 + 3 * 8 + 4 + 4;
constexpr std::uint64_t kHypothesisBytes = 2 + 2;

void write_feature(Writer& w, const RangedFeature& f, double max_range_m) {
  w.put(std::int32_t(f.camera));
  w.put(float(f.pixel.x())), w.put(float(f.pixel.y()));
  for (int k = 0; k < 3; ++k) w.put(f.origin_world[k]);
  for (int k = 0; k < 3; ++k) w.put(f.direction_world[k]);
  w.put(std::int32_t(f.best));
  w.put(std::uint32_t(f.ranges.size()));
  for (float r : f.ranges) w.put(range_code(r, max_range_m));
  for (float c : f.costs) w.put(to_bfloat16(c));
}

RangedFeature read_feature(Reader& r, double max_range_m) {
  RangedFeature f;
  f.camera = r.get<std::int32_t>();
  const float px = r.get<float>(), py = r.get<float>();
  f.pixel = Vec2(px, py);
  for (int k = 0; k < 3; ++k) f.origin_world[k] = r.get<double>();
  for (int k = 0; k < 3; ++k) f.direction_world[k] = r.get<double>();
  f.best = r.get<std::int32_t>();
  const std::uint32_t n = r.count("hypotheses", kHypothesisBytes);
  if (f.best < -1 || f.best >= std::int64_t(n))
    throw IoError(r.path(), "corrupt ranges file: best index out of range");
  f.ranges.resize(n);
  f.costs.resize(n);
  for (auto& x : f.ranges) x = float(r.get<std::uint16_t>() * (max_range_m / 65535.0));
  for (auto& x : f.costs) x = from_bfloat16(r.get<std::uint16_t>());
  return f;
}

}  // namespace

float quantise_range(float range_m, double max_range_m) {
  return float(range_code(range_m, max_range_m) * (max_range_m / 65535.0));
}

float quantise_cost(float cost) { return from_bfloat16(to_bfloat16(cost)); }

void write_ranges(const std::string& path, const RangesFile& file) {
  if (!(file.max_range_m > 0 && file.max_range_m < 1000))
    throw IoError(path, "max_range_m must be in (0, 1000) m");
  for (const auto& v : file.views)
    for (const auto& f : v.features) {
      if (f.ranges.size() != f.costs.size())
        throw ShapeError("ranges file: a feature of view " + v.view_id +
                         " has different range and cost counts");
      for (float r : f.ranges)
        if (!(r >= 0 && r <= file.max_range_m))
          throw ShapeError("ranges file: view " + v.view_id + " has a range of " +
                           std::to_string(r) + " m outside 0..max_range_m");
    }
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw IoError(tmp, "cannot open for writing");
    Writer w(out);
    out.write(kMagic, 8);
    w.put(kRangesFormatVersion);
    w.put_string(file.dataset);
    w.put(std::uint32_t(file.cameras.size()));
    for (int c : file.cameras) w.put(std::int32_t(c));
    w.put(file.max_range_m);
    w.put_string(file.rig ? io::rig_to_json_text(*file.rig) : std::string());
    w.put(std::uint32_t(file.views.size()));
    for (const ViewRanges& v : file.views) {
      w.put_string(v.view_id);
      w.put(std::uint32_t(v.features.size()));
      for (const RangedFeature& f : v.features) write_feature(w, f, file.max_range_m);
    }
    out.flush();
    if (!out) throw IoError(tmp, "write failed");
  });
}

RangesFile read_ranges(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open ranges file");
  return read_ranges_from(in, path);
}

RangesFile read_ranges_from(std::istream& in, const std::string& path) {
  const std::uint64_t size = remaining_bytes(in, path);
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0)
    throw IoError(path, "not an evgrid ranges file (bad magic)");
  Reader r(in, path, size - 8);  // the magic was read whole: size >= 8
  const auto version = r.get<std::uint32_t>();
  if (version != 1 && version != kRangesFormatVersion)
    throw IoError(path, "ranges format version " + std::to_string(version) +
                            " is not supported (this build reads 1 to " +
                            std::to_string(kRangesFormatVersion) + ")");
  RangesFile file;
  file.dataset = r.get_string();
  file.cameras.resize(r.count("cameras", 4));
  for (int& c : file.cameras) c = r.get<std::int32_t>();
  file.max_range_m = r.get<double>();
  if (!(file.max_range_m > 0 && file.max_range_m < 1000))
    throw IoError(path, "corrupt ranges file: bad max_range_m");
  if (version >= 2) {
    const std::string rig = r.get_string();
    if (!rig.empty()) file.rig = io::rig_from_json_text(rig, path);
  }
  file.views.resize(r.count("views", kMinViewBytes));
  std::unordered_set<std::string> ids;
  for (ViewRanges& v : file.views) {
    v.view_id = r.get_string();
    if (!ids.insert(v.view_id).second)
      throw InputError(path, 0, "view " + v.view_id, "appears twice in the ranges file");
    v.features.resize(r.count("features", kMinFeatureBytes));
    for (RangedFeature& f : v.features) f = read_feature(r, file.max_range_m);
  }
  if (in.peek() != std::char_traits<char>::eof())
    throw IoError(path, "corrupt ranges file: trailing bytes");
  return file;
}

std::vector<ViewRanges> take_views(RangesFile& file, const std::vector<std::string>& ids,
                                   const std::string& path, const std::string& key) {
  std::vector<ViewRanges> out;
  for (const std::string& id : ids) {
    auto it = std::find_if(file.views.begin(), file.views.end(),
                           [&](const ViewRanges& r) { return r.view_id == id; });
    if (it == file.views.end())
      throw InputError(path, 0, key, "holds no ranges of view '" + id + "'");
    out.push_back(std::move(*it));
  }
  return out;
}

}  // namespace evg::io
