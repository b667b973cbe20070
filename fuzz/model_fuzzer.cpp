// The learned-model reader (evg::mapper::load_sensor_model_from, which load_sensor_model
// calls: `map --model`, `learn`'s output) on arbitrary bytes in memory.
#include <cstddef>
#include <cstdint>

#include "evg/evidence/sensor_model.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto in = evg::fuzz::as_stream(data, size);
  evg::fuzz::read_or_refuse([&] { return evg::mapper::load_sensor_model_from(in, "model.json"); });
  return 0;
}
