// The scene reader (evg::sim::load_scene_from, which load_scene calls) on arbitrary text: the
// YAML parse, every section's typed reads and validation, and the building of each object's
// meshes (walls, doors, boxes, chairs, pillars, plants). The scene "lies" alone in an empty
// folder, so a mesh, texture or poses file it names is refused as missing: assimp and
// OpenImageIO are not fuzzed here.
#include <cstddef>
#include <cstdint>

#include "evg/sim/scene.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const evg::fuzz::EmptyFolder folder;
  static const std::string path = folder.path() + "/fuzz.scene";
  auto in = evg::fuzz::as_stream(data, size);
  evg::fuzz::read_or_refuse([&] { return evg::sim::load_scene_from(in, path); });
  return 0;
}
