#pragma once
// A scratch directory removed when the test ends.
#include <string>

namespace evg::test {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// The whole content of the file at `path` (empty if it cannot be read).
std::string read_file(const std::string& path);

}  // namespace evg::test
