// The Embree device and scene: built once per Renderer, released in reverse order.
#include <string>

#include "evg/core/error.hpp"
#include "render_internal.hpp"

namespace evg::sim::render_detail {
namespace {

void check_mesh(const World& world, std::size_t index) {
  const Mesh& mesh = world.meshes[index];
  const std::string where = "meshes[" + std::to_string(index) + "] (" + mesh.name + ")";
  if (mesh.material < 0 || mesh.material >= int(world.materials.size()))
    throw InputError("world", 0, where + ".material",
                     "index " + std::to_string(mesh.material) + " is not a material");
  if (mesh.material >= 255)
    throw InputError("world", 0, where + ".material", "material ids must be below 255");
  if (mesh.object < -1 || mesh.object >= int(world.objects.size()))
    throw InputError("world", 0, where + ".object",
                     "index " + std::to_string(mesh.object) + " is not an object");
  if (mesh.object >= 65535)  // instance images are 16-bit, object index + 1
    throw InputError("world", 0, where + ".object", "object ids must be below 65535");
  const int n = int(mesh.vertices.size());
  for (const auto& tri : mesh.triangles)
    if (tri.minCoeff() < 0 || tri.maxCoeff() >= n)
      throw InputError("world", 0, where + ".triangles", "vertex index out of range");
  if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.vertices.size())
    throw InputError("world", 0, where + ".uvs", "needs one uv per vertex");
}

void attach_mesh(RTCDevice device, RTCScene scene, const Mesh& mesh, unsigned id) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.vertices.size()));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.triangles.size()));
  if (vertices && indices) {
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) vertices[3 * i + k] = mesh.vertices[i][k];
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) indices[3 * i + k] = unsigned(mesh.triangles[i][k]);
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(scene, geometry, id);
  rtcReleaseGeometry(geometry);  // the scene holds it now
}

}  // namespace

EmbreeScene::EmbreeScene(const World& world) {
  for (std::size_t i = 0; i < world.meshes.size(); ++i) check_mesh(world, i);
  device_ = rtcNewDevice(nullptr);
  if (!device_)
    throw Error("Embree: cannot create a device (error " +
                std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(device_, &EmbreeScene::on_error, this);
  if (rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) packet_width_ = 16;
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);  // static: pay once, trace often
  for (std::size_t i = 0; i < world.meshes.size(); ++i)
    if (!world.meshes[i].triangles.empty())
      attach_mesh(device_, scene_, world.meshes[i], unsigned(i));
  rtcCommitScene(scene_);
  try {
    check("building the scene");
  } catch (...) {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
    throw;
  }
}

EmbreeScene::~EmbreeScene() {
  rtcReleaseScene(scene_);
  rtcReleaseDevice(device_);
}

void EmbreeScene::on_error(void* self, RTCError code, const char* message) {
  auto* scene = static_cast<EmbreeScene*>(self);
  std::lock_guard<std::mutex> lock(scene->mutex_);
  if (scene->first_error_.empty())
    scene->first_error_ =
        "Embree error " + std::to_string(int(code)) + ": " + (message ? message : "(no message)");
}

void EmbreeScene::check(const std::string& during) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!first_error_.empty()) throw Error(first_error_ + " (while " + during + ")");
}

}  // namespace evg::sim::render_detail
