// The learned-model reader (evg::mapper::load_sensor_model: `map --model`, `learn`'s output)
// on arbitrary bytes.
#include <cstddef>
#include <cstdint>

#include "evg/evidence/sensor_model.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const evg::fuzz::InputFile file("model.json");
  file.write(data, size);
  evg::fuzz::read_or_refuse([&] { return evg::mapper::load_sensor_model(file.path()); });
  return 0;
}
