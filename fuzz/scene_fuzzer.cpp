// The scene reader (evg::sim::load_scene) on arbitrary text. The scene lies alone in its
// folder, so a reference to a mesh or texture is refused as missing: the parser is fuzzed,
// not assimp or OpenImageIO.
#include <cstddef>
#include <cstdint>

#include "evg/sim/scene.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const evg::fuzz::InputFile file("fuzz.scene");
  file.write(data, size);
  evg::fuzz::read_or_refuse([&] { return evg::sim::load_scene(file.path()); });
  return 0;
}
