#include "evg/test/fuzz_regressions.hpp"

#include <algorithm>
#include <filesystem>

namespace evg::test {

std::vector<std::string> fuzz_regressions(const std::string& target) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(EVG_SOURCE_DIR) / "fuzz" / "regressions" / target;
  std::vector<std::string> files;
  if (fs::is_directory(dir))
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace evg::test
