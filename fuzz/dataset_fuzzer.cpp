// The data-set reader (evg::io::read_dataset: DIR/dataset.json) on arbitrary bytes.
#include <cstddef>
#include <cstdint>

#include "evg/io/dataset.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const evg::fuzz::InputFile file("dataset.json");
  file.write(data, size);
  evg::fuzz::read_or_refuse([&] { return evg::io::read_dataset(file.dir()); });
  return 0;
}
