// The calibration reader (evg::io::read_calibration_from, which read_calibration calls: the
// output of `evgrid calibrate`) on arbitrary bytes in memory.
#include <cstddef>
#include <cstdint>

#include "evg/io/calibration_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto in = evg::fuzz::as_stream(data, size);
  evg::fuzz::read_or_refuse([&] { return evg::io::read_calibration_from(in, "calibration.json"); });
  return 0;
}
