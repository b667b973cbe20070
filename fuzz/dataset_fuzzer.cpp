// The data-set reader (evg::io::read_dataset_from, which read_dataset calls on
// DIR/dataset.json) on arbitrary bytes in memory.
#include <cstddef>
#include <cstdint>

#include "evg/io/dataset.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto in = evg::fuzz::as_stream(data, size);
  evg::fuzz::read_or_refuse([&] { return evg::io::read_dataset_from(in, "fuzz"); });
  return 0;
}
