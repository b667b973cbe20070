#pragma once
// The readers take paths, so each fuzz input is written to one file in a folder of this
// process's own (removed at exit), and the reader is pointed at it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "evg/core/error.hpp"

namespace evg::fuzz {

class InputFile {
 public:
  /// `name` inside a fresh, otherwise empty folder under the system's temporary directory.
  explicit InputFile(const std::string& name);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Replaces the file's contents with the fuzz input.
  void write(const std::uint8_t* data, std::size_t size) const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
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
