// Renderer throughput on the default hallway (scenes/hallway.scene), one 640 x 480 camera of
// the first traverse view: Embree's bare primary-ray packets (intersect only) side by side with
// the full shaded render (textured + plain + depth + material ids) and its variants.
// Each reports wall time and the CPU time of all threads: on a shared, loaded machine the
// CPU-time ratios are the stable figures.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "evg/core/rig.hpp"
#include "evg/io/image_io.hpp"
#include "evg/sim/render.hpp"
#include "evg/sim/scene.hpp"

namespace {

using evg::Pose;
using evg::Vec3;

struct Setup {
  evg::sim::Scene scene;
  evg::RigCamera camera;
  Pose T_world_camera, T_world_projector;
  Setup() : scene(evg::sim::load_scene(std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene")) {
    const evg::Rig rig = evg::make_equilateral_rig(scene.rig);
    camera = rig.cameras.at(0);
    camera.model.k1 = 0.05;  // the imperfections a simulated camera carries
    camera.model.cx += 2.0;
    const auto& t = scene.traverse;
    const Pose T_world_rig = evg::make_pose(
        Vec3(t.start.x(), t.start.y(), scene.floor_z + t.rig_height_m), t.direction_rad);
    T_world_camera = T_world_rig * camera.T_rig_camera;
    T_world_projector = T_world_rig * scene.projector.T_rig_projector;
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

// The same camera rays the renderer traces, in rtcIntersect16 (or 8) packets of 4 x 4 (4 x 2)
// pixels over 16 x 16 tiles, both cores, nothing else: the ceiling for the renderer.
class BarePackets {
 public:
  explicit BarePackets(const evg::sim::World& world) {
    device_ = rtcNewDevice(nullptr);
    scene_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    for (const auto& mesh : world.meshes) {
      if (mesh.triangles.empty()) continue;
      RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, mesh.vertices.size()));
      auto* i = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
          g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, mesh.triangles.size()));
      for (std::size_t k = 0; k < mesh.vertices.size(); ++k)
        for (int c = 0; c < 3; ++c) v[3 * k + c] = mesh.vertices[k][c];
      for (std::size_t k = 0; k < mesh.triangles.size(); ++k)
        for (int c = 0; c < 3; ++c) i[3 * k + c] = unsigned(mesh.triangles[k][c]);
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene_, g);
      rtcReleaseGeometry(g);
    }
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("embree");
  }
  ~BarePackets() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }

  /// Returns the number of hits (so the work cannot be optimised away).
  int trace(const evg::CameraModel& m, const Pose& T_world_camera,
            const std::vector<Eigen::Vector3f>& rays) const {
    const int tiles_x = (m.width + 15) / 16, tiles = tiles_x * ((m.height + 15) / 16);
    std::vector<int> hits(std::size_t(tiles), 0);
    const Eigen::Matrix3f R = T_world_camera.linear().cast<float>();
    const Eigen::Vector3f o = T_world_camera.translation().cast<float>();
    tbb::parallel_for(0, tiles, [&](int t) {
      const int tx = (t % tiles_x) * 16, ty = (t / tiles_x) * 16;
      for (int y0 = ty; y0 < std::min(ty + 16, m.height); y0 += 4)
        for (int x0 = tx; x0 < std::min(tx + 16, m.width); x0 += 4) {
          alignas(64) RTCRayHit16 rh;
          alignas(64) int valid[16];
          for (int i = 0; i < 16; ++i) {
            const int x = x0 + i % 4, y = y0 + i / 4;
            valid[i] = x < m.width && y < m.height ? -1 : 0;
            const Eigen::Vector3f d =
                R * (valid[i] ? rays[std::size_t(y) * m.width + x] : Eigen::Vector3f::UnitZ());
            rh.ray.org_x[i] = o.x(), rh.ray.org_y[i] = o.y(), rh.ray.org_z[i] = o.z();
            rh.ray.dir_x[i] = d.x(), rh.ray.dir_y[i] = d.y(), rh.ray.dir_z[i] = d.z();
            rh.ray.tnear[i] = 0, rh.ray.tfar[i] = 1e30f, rh.ray.time[i] = 0;
            rh.ray.mask[i] = ~0u, rh.ray.id[i] = unsigned(i), rh.ray.flags[i] = 0;
            rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          }
          RTCIntersectContext context;
          rtcInitIntersectContext(&context);
          context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
          rtcIntersect16(valid, scene_, &context, &rh);
          for (int i = 0; i < 16; ++i)
            hits[std::size_t(t)] += valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        }
    });
    int total = 0;
    for (int h : hits) total += h;
    return total;
  }

 private:
  RTCDevice device_;
  RTCScene scene_;
};

void BM_EmbreeBarePrimaryPackets(benchmark::State& state) {
  const Setup& s = setup();
  const BarePackets bare(s.scene.world);
  const evg::CameraModel& m = s.camera.model;
  std::vector<Eigen::Vector3f> rays(std::size_t(m.width) * m.height);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      rays[std::size_t(y) * m.width + x] = m.ray(evg::Vec2(x, y)).cast<float>();
  for (auto _ : state) benchmark::DoNotOptimize(bare.trace(m, s.T_world_camera, rays));
  state.SetItemsProcessed(state.iterations() * m.width * m.height);
}
BENCHMARK(BM_EmbreeBarePrimaryPackets)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// Full shaded linear set: textured + plain + depth + material, from one primary trace.
void BM_RenderShaded(benchmark::State& state) {
  const Setup& s = setup();
  evg::sim::RenderSettings settings;
  settings.albedo_samples = int(state.range(0));
  settings.packets = state.range(1) != 0;
  const evg::sim::Renderer renderer(s.scene.world, settings);
  const evg::CameraModel& m = s.camera.model;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        renderer.render_linear(m, s.T_world_camera, s.T_world_projector, s.scene.projector));
  state.SetItemsProcessed(state.iterations() * m.width * m.height);
  state.SetLabel(std::string(settings.packets ? "packets" : "single rays") + ", " +
                 std::to_string(settings.albedo_samples) + " albedo samples");
}
BENCHMARK(BM_RenderShaded)
    ->Args({4, 1})
    ->Args({1, 1})
    ->Args({4, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The setup's camera with a simulated camera's response: gamma, noise and blur.
evg::sim::RenderCamera responding_camera(const Setup& s) {
  evg::sim::RenderCamera camera;
  camera.model = s.camera.model;
  camera.T_world_camera = s.T_world_camera;
  camera.imperfections.gamma = {0.9, 1.05, 1.15};
  camera.imperfections.noise_sigma = 1.5;
  camera.imperfections.blur_x_px = 0.5;
  camera.imperfections.blur_y_px = 0.3;
  return camera;
}

// What simulate calls: the shaded set plus blur, gamma, noise and 8-bit quantisation of both.
void BM_RenderWithCameraResponse(benchmark::State& state) {
  const Setup& s = setup();
  const evg::sim::Renderer renderer(s.scene.world);
  const evg::sim::RenderCamera camera = responding_camera(s);
  for (auto _ : state)
    benchmark::DoNotOptimize(renderer.render(camera, s.T_world_projector, s.scene.projector));
  state.SetItemsProcessed(state.iterations() * camera.model.width * camera.model.height);
}
BENCHMARK(BM_RenderWithCameraResponse)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// Writing the images simulate writes for one camera: the textured and plain 8-bit images
// (as camera images, 0, or with the settings of any other picture, 1) and the material ids
// (as labels, 0, or as a picture, 1); one thread. Bytes written are the counter.
void BM_WriteCameraPngs(benchmark::State& state) {
  const Setup& s = setup();
  const evg::sim::Renderer renderer(s.scene.world);
  const evg::sim::RenderedImages r =
      renderer.render(responding_camera(s), s.T_world_projector, s.scene.projector);
  const bool as_pictures = state.range(0) != 0;
  using evg::io::PngContent;
  const PngContent photo = as_pictures ? PngContent::kPicture : PngContent::kCameraImage;
  const PngContent labels = as_pictures ? PngContent::kPicture : PngContent::kLabels;
  const std::string dir = std::filesystem::temp_directory_path() / "evg_bench_png";
  std::filesystem::create_directories(dir);
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    evg::io::write_png(dir + "/t.png", r.textured, photo);
    evg::io::write_png(dir + "/p.png", r.plain, photo);
    evg::io::write_png(dir + "/m.png", r.material, labels);
    bytes = std::filesystem::file_size(dir + "/t.png") +
            std::filesystem::file_size(dir + "/p.png") + std::filesystem::file_size(dir + "/m.png");
  }
  std::filesystem::remove_all(dir);
  state.counters["bytes"] = double(bytes);
}
BENCHMARK(BM_WriteCameraPngs)
    ->ArgName("as_pictures")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

// The single-threaded single-ray reference the tests compare against.
void BM_RenderReference(benchmark::State& state) {
  const Setup& s = setup();
  const evg::sim::Renderer renderer(s.scene.world);
  const evg::CameraModel& m = s.camera.model;
  for (auto _ : state)
    benchmark::DoNotOptimize(renderer.render_linear_reference(
        m, s.T_world_camera, s.T_world_projector, s.scene.projector));
  state.SetItemsProcessed(state.iterations() * m.width * m.height);
}
BENCHMARK(BM_RenderReference)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
