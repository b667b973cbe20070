// The calibration reader (evg::io::read_calibration, the output of `evgrid calibrate`) on
// arbitrary bytes.
#include <cstddef>
#include <cstdint>

#include "evg/io/calibration_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const evg::fuzz::InputFile file("calibration.json");
  file.write(data, size);
  evg::fuzz::read_or_refuse([&] { return evg::io::read_calibration(file.path()); });
  return 0;
}
