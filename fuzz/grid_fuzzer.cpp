// The grid readers (evg::io: .evg header, float and uint8 cells, and the .evc colour
// companion; the `_from` entry points the path readers call) on arbitrary bytes in memory;
// the magic decides which of them get past the header.
#include <cstddef>
#include <cstdint>

#include "evg/io/grid_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using evg::fuzz::as_stream;
  using evg::fuzz::read_or_refuse;
  const std::string name = "fuzz.evg";
  read_or_refuse([&] {
    auto in = as_stream(data, size);
    return evg::io::read_grid_info_from(in, name);
  });
  read_or_refuse([&] {
    auto in = as_stream(data, size);
    return evg::io::read_grid_f32_from(in, name);
  });
  read_or_refuse([&] {
    auto in = as_stream(data, size);
    return evg::io::read_grid_u8_from(in, name);
  });
  read_or_refuse([&] {
    auto in = as_stream(data, size);
    return evg::io::read_colours_from(in, name);
  });
  return 0;
}
