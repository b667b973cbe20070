// The fast colour kernel: every exposed opaque cell splatted over the pixels its bounding
// sphere can reach, each such pixel's ray tested against the cell's box (slab test) and the
// nearest entry distance kept in a per-image z-buffer. The same cell wins a pixel as in the
// reference ray walk, without walking the empty space in front of it.
#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "evg/mapper/colour.hpp"
#include "evg/mapper/colour_detail.hpp"

namespace evg::mapper {
namespace {

struct SplatCamera {
  Eigen::Matrix3f R_camera_world;
  Eigen::Vector3f t_camera_world;
  Eigen::Vector3f origin_world;  ///< camera centre
  float fx, fy, cx, cy, k1, k2;
  float x_bound, y_bound;  ///< |normalised coordinate| beyond which no pixel can be reached
  int width, height;
  std::vector<Eigen::Array3f> inv_dir_world;  ///< per sampled pixel: 1 / ray direction
};

SplatCamera splat_camera(const ColourSource& src, int stride) {
  const Pose T_camera_world = src.T_world_camera.inverse();
  const CameraModel& c = src.camera;
  SplatCamera s;
  s.R_camera_world = T_camera_world.linear().cast<float>();
  s.t_camera_world = T_camera_world.translation().cast<float>();
  s.origin_world = src.T_world_camera.translation().cast<float>();
  s.fx = float(c.fx), s.fy = float(c.fy), s.cx = float(c.cx), s.cy = float(c.cy);
  s.k1 = float(c.k1), s.k2 = float(c.k2);
  // Undistorted bounds of the image with a margin, so distortion cannot fold far points in.
  s.x_bound = 1.5f * float(std::max(c.cx + 0.5, c.width - 0.5 - c.cx) / c.fx);
  s.y_bound = 1.5f * float(std::max(c.cy + 0.5, c.height - 0.5 - c.cy) / c.fy);
  s.width = c.width, s.height = c.height;
  s.inv_dir_world.assign(std::size_t(c.width) * c.height, Eigen::Array3f::Zero());
  for (int v = 0; v < c.height; v += stride)
    for (int u = 0; u < c.width; u += stride)
      s.inv_dir_world[std::size_t(v) * c.width + u] =
          (src.T_world_camera.linear() * c.ray(Vec2(u, v))).cast<float>().array().inverse();
  return s;
}

/// First multiple of stride at or above x.
int stride_ceil(int x, int stride) { return ((x + stride - 1) / stride) * stride; }

/// Pixel rectangle [x0, x1] x [y0, y1] the cell's bounding sphere can reach; false if none.
bool footprint(const SplatCamera& cam, const Eigen::Vector3f& p_camera, float radius, int stride,
               int (&rect)[4]) {
  const float z = p_camera.z() - radius;  // nearest depth of the sphere
  if (z <= 1e-4f) {                       // the camera is at the cell: every pixel may see it
    rect[0] = rect[2] = 0, rect[1] = cam.width - 1, rect[3] = cam.height - 1;
    return true;
  }
  const float x = p_camera.x() / p_camera.z(), y = p_camera.y() / p_camera.z(), half = radius / z;
  if (std::abs(x) - half > cam.x_bound || std::abs(y) - half > cam.y_bound) return false;
  const float r2 = x * x + y * y;
  const float f = 1.0f + r2 * (cam.k1 + cam.k2 * r2);
  const float scale = std::max(f, f + 2.0f * r2 * (cam.k1 + 2.0f * cam.k2 * r2));
  const float u = cam.fx * x * f + cam.cx, v = cam.fy * y * f + cam.cy;
  const float hu = cam.fx * half * scale + 1.0f, hv = cam.fy * half * scale + 1.0f;
  rect[0] = stride_ceil(std::max(0, int(std::ceil(u - hu))), stride);
  rect[1] = std::min(cam.width - 1, int(std::floor(u + hu)));
  rect[2] = stride_ceil(std::max(0, int(std::ceil(v - hv))), stride);
  rect[3] = std::min(cam.height - 1, int(std::floor(v + hv)));
  return rect[0] <= rect[1] && rect[2] <= rect[3];
}

void splat_image(const std::vector<Eigen::Vector3f>& corners, float cell_size,
                 const SplatCamera& cam, const ColourOptions& o,
                 std::vector<std::int32_t>& winners) {
  std::vector<float> depth(winners.size(), std::numeric_limits<float>::infinity());
  const float near = float(o.near_m), far = float(o.max_range_m);
  const float radius = 0.8660254f * cell_size;
  const int stride = o.pixel_stride;
  const Eigen::Vector3f half_cell = Eigen::Vector3f::Constant(0.5f * cell_size);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector3f p_camera =
        cam.R_camera_world * (corners[i] + half_cell) + cam.t_camera_world;
    if (p_camera.z() < near - radius || p_camera.z() > far + radius) continue;
    int rect[4];
    if (!footprint(cam, p_camera, radius, stride, rect)) continue;
    const Eigen::Array3f lo = (corners[i] - cam.origin_world).array();
    const Eigen::Array3f hi = lo + cell_size;
    // No ray can enter the cell nearer than this: pixels already won nearer skip the slab test.
    const float nearest = (lo + 0.5f * cell_size).matrix().norm() - radius;
    for (int py = rect[2]; py <= rect[3]; py += stride) {
      for (int px = rect[0]; px <= rect[1]; px += stride) {
        const std::size_t idx = std::size_t(py) * cam.width + px;
        if (depth[idx] <= nearest) continue;
        const Eigen::Array3f& inv = cam.inv_dir_world[idx];
        const Eigen::Array3f ta = lo * inv, tb = hi * inv;
        const float t_enter = std::max(ta.min(tb).maxCoeff(), 0.0f);
        const float t_exit = ta.max(tb).minCoeff();
        if (t_enter > t_exit || t_exit < near || t_enter > far || !(t_enter < depth[idx])) continue;
        depth[idx] = t_enter;
        winners[idx] = std::int32_t(i);
      }
    }
  }
}

}  // namespace

CellColours project_colours(const DenseGrid<float>& log_odds,
                            const std::vector<ColourSource>& sources, const ColourOptions& options,
                            const ProgressFn& progress) {
  options.validate();
  detail::check_sources(sources);
  CellColours out;
  out.spec = log_odds.spec();
  out.cells = exposed_opaque_cells(log_odds, options.opaque_above, &out.opaque_cells);
  std::vector<Eigen::Vector3f> corners(out.cells.size());  // min corner of each cell
  for (std::size_t i = 0; i < out.cells.size(); ++i) {
    const CellIndex c = out.spec.cell_of_linear(out.cells[i]);
    corners[i] = (out.spec.origin + c.cast<double>() * out.spec.cell_size).cast<float>();
  }
  const float cell_size = float(out.spec.cell_size);
  detail::paint_all(
      sources, options,
      [&](std::size_t s, std::vector<std::int32_t>& winners) {
        splat_image(corners, cell_size, splat_camera(sources[s], options.pixel_stride), options,
                    winners);
      },
      out, progress);
  return out;
}

}  // namespace evg::mapper
