// The ranges reader (evg::io::read_ranges_from, which read_ranges calls: the output of
// `evgrid stereo`) on arbitrary bytes in memory.
#include <cstddef>
#include <cstdint>

#include "evg/io/ranges_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto in = evg::fuzz::as_stream(data, size);
  evg::fuzz::read_or_refuse([&] { return evg::io::read_ranges_from(in, "fuzz.evr"); });
  return 0;
}
