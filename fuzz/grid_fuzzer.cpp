// The grid readers (evg::io: .evg header, float and uint8 cells, and the .evc colour
// companion) on arbitrary bytes; the magic decides which of them get past the header.
#include <cstddef>
#include <cstdint>

#include "evg/io/grid_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const evg::fuzz::InputFile file("fuzz.evg");
  file.write(data, size);
  const std::string& path = file.path();
  evg::fuzz::read_or_refuse([&] { return evg::io::read_grid_info(path); });
  evg::fuzz::read_or_refuse([&] { return evg::io::read_grid_f32(path); });
  evg::fuzz::read_or_refuse([&] { return evg::io::read_grid_u8(path); });
  evg::fuzz::read_or_refuse([&] { return evg::io::read_colours(path); });
  return 0;
}
