#include "evg/sim/projector.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "evg/core/error.hpp"
#include "evg/sim/camera_response.hpp"

namespace evg::sim {
namespace {

// Normalises a smoothed noise field to zero mean, unit spread and squashes it so that blobs
// are nearly black or nearly white with soft edges (what a diffuser-mottled laser gives).
void to_blobs(ImageF& field) {
  double sum = 0, sum2 = 0;
  for (float v : field.data) {
    sum += v;
    sum2 += double(v) * v;
  }
  const double n = double(field.data.size());
  const double mean = sum / n;
  const double sd = std::sqrt(std::max(1e-20, sum2 / n - mean * mean));
  for (float& v : field.data) v = float(0.5 * (1.0 + std::tanh(2.0 * (v - mean) / sd)));
}

}  // namespace

void validate_projector(const ProjectorParams& p, const std::string& where) {
  auto bad = [&](const char* key, const std::string& why) { throw InputError(where, 0, key, why); };
  if (!(p.hfov_rad > 0 && p.hfov_rad <= 3.0)) bad("hfov_rad", "must be in (0, 3] rad");
  if (!(p.vfov_rad > 0 && p.vfov_rad <= 3.0)) bad("vfov_rad", "must be in (0, 3] rad");
  if (p.pattern_px < 16 || p.pattern_px > 8192) bad("pattern_px", "must be in 16..8192");
  if (!(p.blob_px >= 0.5 && p.blob_px <= 64)) bad("blob_px", "must be in [0.5, 64] px");
  if (!(p.intensity >= 0) || !std::isfinite(p.intensity)) bad("intensity", "must be >= 0");
}

ProjectorPattern::ProjectorPattern(const ProjectorParams& params) : params_(params) {
  validate_projector(params);
  const double tan_h = std::tan(0.5 * params.hfov_rad), tan_v = std::tan(0.5 * params.vfov_rad);
  const int width = params.pattern_px;
  const int height = std::max(2, int(std::lround(width * tan_v / tan_h)));
  fx_ = fy_ = float(0.5 * width / tan_h);
  cx_ = 0.5f * float(width - 1);
  cy_ = 0.5f * float(height - 1);
  image_ = ImageF(width, height, 1);
  // Counter-based noise: the same pattern on every platform and standard library.
  for (std::size_t i = 0; i < image_.data.size(); ++i)
    image_.data[i] = float(gaussian_noise(params.seed, i));
  image_ = gaussian_blur(image_, params.blob_px, params.blob_px);
  to_blobs(image_);
}

bool ProjectorPattern::same_pattern(const ProjectorParams& o) const {
  return o.hfov_rad == params_.hfov_rad && o.vfov_rad == params_.vfov_rad &&
         o.pattern_px == params_.pattern_px && o.blob_px == params_.blob_px &&
         o.seed == params_.seed;
}

float ProjectorPattern::sample(const Eigen::Vector3f& p) const {
  if (!(p.z() > 1e-6f)) return 0.0f;
  const float u = fx_ * p.x() / p.z() + cx_, v = fy_ * p.y() / p.z() + cy_;
  // The pattern's frame ends half a pixel outside the outer pixel centres.
  if (!(u >= -0.5f && v >= -0.5f && u <= image_.width - 0.5f && v <= image_.height - 0.5f))
    return 0.0f;
  const float uc = std::clamp(u, 0.0f, float(image_.width - 1));
  const float vc = std::clamp(v, 0.0f, float(image_.height - 1));
  const int x0 = std::min(int(uc), image_.width - 2), y0 = std::min(int(vc), image_.height - 2);
  const float fx = uc - x0, fy = vc - y0;
  const float* r0 = image_.row(y0) + x0;
  const float* r1 = image_.row(y0 + 1) + x0;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

}  // namespace evg::sim
