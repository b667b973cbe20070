#pragma once
// The fuzz targets drive the readers' stream entry points (`read_*_from`, `load_*_from`) on
// the input's bytes in memory: the parsing code the path readers run once they have opened
// the file, with no file written or opened per input (docs/reliability.md, "Fuzzing").
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "evg/core/error.hpp"

namespace evg::fuzz {

/// The input as a seekable binary stream (one copy of at most -max_len bytes).
[[nodiscard]] inline std::istringstream as_stream(const std::uint8_t* data, std::size_t size) {
  return std::istringstream(std::string(reinterpret_cast<const char*>(data), size),
                            std::ios::in | std::ios::binary);
}

/// A fresh, empty folder under the system's temporary directory (removed at exit): where the
/// scene target places its scene, so that every file a fuzzed scene names is missing.
class EmptyFolder {
 public:
  EmptyFolder();
  ~EmptyFolder();
  EmptyFolder(const EmptyFolder&) = delete;
  EmptyFolder& operator=(const EmptyFolder&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Calls `read()` and lets an evg::Error (the refusal naming the file that the readers
/// promise) pass; any other exception escapes to libFuzzer, which reports it as a finding.
template <class Read>
void read_or_refuse(Read read) {
  try {
    (void)read();
  } catch (const evg::Error&) {
  }
}

}  // namespace evg::fuzz
