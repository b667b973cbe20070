#include "evg/stereo/rectify.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "evg/core/error.hpp"

namespace evg::mapper {
namespace {

// Bilinear sample of channel c of an 8-bit image, clamped to the edge.
float bilinear(const ImageU8& img, float sx, float sy, int c) {
  const float x = std::clamp(sx, 0.0f, float(img.width - 1));
  const float y = std::clamp(sy, 0.0f, float(img.height - 1));
  const int x0 = int(x);
  const int y0 = int(y);
  const int x1 = std::min(x0 + 1, img.width - 1);
  const int y1 = std::min(y0 + 1, img.height - 1);
  const float ax = x - x0;
  const float ay = y - y0;
  const float top = (1 - ax) * img.at(x0, y0, c) + ax * img.at(x1, y0, c);
  const float bottom = (1 - ax) * img.at(x0, y1, c) + ax * img.at(x1, y1, c);
  return (1 - ay) * top + ay * bottom;
}

// Channel of the raw image that feeds output colour channel c (grey images feed all three).
int source_channel(const ImageU8& raw, int c) { return raw.channels >= 3 ? c : 0; }

void check_image(const ImageU8& raw, const CameraModel& model, std::size_t cam) {
  if (raw.width != model.width || raw.height != model.height)
    throw ShapeError("camera " + std::to_string(cam) + ": image is " + std::to_string(raw.width) +
                     "x" + std::to_string(raw.height) + " but the calibration says " +
                     std::to_string(model.width) + "x" + std::to_string(model.height));
  if (raw.channels != 1 && raw.channels != 3 && raw.channels != 4)
    throw ShapeError("camera " + std::to_string(cam) + ": image has " +
                     std::to_string(raw.channels) + " channels, expected 1, 3 or 4");
}

}  // namespace

MatchImage::MatchImage(int w, int h, int border_px, int channel_count)
    : width(w), height(h), border(border_px), channels(channel_count) {
  data.assign(stride() * std::size_t(h + 2 * border_px), 0.0f);
}

Rectifier::Rectifier(const Rig& rig) : raw_(rig), ideal_(rig) {
  maps_.resize(rig.size());
  for (std::size_t i = 0; i < rig.size(); ++i) {
    rig.cameras[i].model.validate(rig.cameras[i].name);
    ideal_.cameras[i].model = rig.cameras[i].model.undistorted();
    maps_[i] = corrected_map(i, {});
  }
}

std::vector<float> Rectifier::corrected_map(std::size_t cam,
                                            const std::function<Vec2(const Vec2&)>& shift) const {
  const CameraModel& raw = raw_.cameras.at(cam).model;
  std::vector<float> map(std::size_t(raw.width) * raw.height * 2);
  tbb::parallel_for(0, raw.height, [&](int v) {
    for (int u = 0; u < raw.width; ++u) {
      const Vec2 ideal(u, v);
      const Vec2 p = raw.raw_pixel_of_ideal(shift ? Vec2(ideal + shift(ideal)) : ideal);
      const std::size_t k = 2 * (std::size_t(v) * raw.width + u);
      map[k] = float(p.x());
      map[k + 1] = float(p.y());
    }
  });
  return map;
}

Vec2 Rectifier::source_pixel(std::size_t cam, int u, int v) const {
  const auto& model = ideal_.cameras.at(cam).model;
  const std::size_t k = 2 * (std::size_t(v) * model.width + u);
  return Vec2(maps_[cam][k], maps_[cam][k + 1]);
}

MatchImage Rectifier::rectify(std::size_t cam, const ImageU8& raw, int border, bool colour) const {
  return rectify(cam, raw, border, colour, maps_.at(cam));
}

MatchImage Rectifier::rectify(std::size_t cam, const ImageU8& raw, int border, bool colour,
                              const std::vector<float>& map) const {
  const CameraModel& model = ideal_.cameras.at(cam).model;
  check_image(raw, model, cam);
  if (map.size() != std::size_t(model.width) * model.height * 2)
    throw ShapeError("camera " + std::to_string(cam) + ": remap table of " +
                     std::to_string(map.size()) + " floats for a " + std::to_string(model.width) +
                     "x" + std::to_string(model.height) + " image");
  MatchImage out(model.width, model.height, border, colour ? 3 : 1);
  tbb::parallel_for(0, model.height, [&](int v) {
    for (int u = 0; u < model.width; ++u) {
      const std::size_t k = 2 * (std::size_t(v) * model.width + u);
      float rgb[3];
      for (int c = 0; c < 3; ++c)
        rgb[c] = bilinear(raw, map[k], map[k + 1], source_channel(raw, c));
      float* px = out.at(u, v);
      if (colour) {
        px[0] = rgb[0], px[1] = rgb[1], px[2] = rgb[2];
      } else {
        px[0] = (rgb[0] + rgb[1] + rgb[2]) / 3.0f;
      }
    }
  });
  return out;
}

ImageU8 Rectifier::rectify_u8(std::size_t cam, const ImageU8& raw) const {
  const MatchImage m = rectify(cam, raw, 0, true);
  ImageU8 out(m.width, m.height, 3);
  for (int v = 0; v < m.height; ++v)
    for (int u = 0; u < m.width; ++u)
      for (int c = 0; c < 3; ++c)
        out.at(u, v, c) = std::uint8_t(std::lround(std::clamp(m.at(u, v)[c], 0.0f, 255.0f)));
  return out;
}

}  // namespace evg::mapper
