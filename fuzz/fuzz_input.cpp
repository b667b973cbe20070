#include "fuzz_input.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace evg::fuzz {

InputFile::InputFile(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("evg-fuzz-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  dir_ = dir.string();
  path_ = (dir / name).string();
}

InputFile::~InputFile() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

void InputFile::write(const std::uint8_t* data, std::size_t size) const {
  std::ofstream out(path_, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  if (!out.flush()) throw std::runtime_error("fuzz harness: cannot write " + path_);
}

}  // namespace evg::fuzz
