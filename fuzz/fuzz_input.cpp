#include "fuzz_input.hpp"

#include <unistd.h>

#include <filesystem>

namespace evg::fuzz {

EmptyFolder::EmptyFolder() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("evg-fuzz-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  path_ = dir.string();
}

EmptyFolder::~EmptyFolder() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace evg::fuzz
