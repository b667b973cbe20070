// The ranges reader (evg::io::read_ranges, the output of `evgrid stereo`) on arbitrary bytes.
#include <cstddef>
#include <cstdint>

#include "evg/io/ranges_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const evg::fuzz::InputFile file("fuzz.ranges");
  file.write(data, size);
  evg::fuzz::read_or_refuse([&] { return evg::io::read_ranges(file.path()); });
  return 0;
}
