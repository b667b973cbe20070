#pragma once
// Runs a command line (the built evgrid) with its output captured, for command-line tests.
#include <string>

#include "evg/test/temp_dir.hpp"

namespace evg::test {

struct CliRun {
  int status = -1;     ///< exit status, -1 if it did not exit normally
  std::string output;  ///< stdout and stderr together
};

/// Runs `binary args` through the shell, its output captured in a file of `tmp`.
[[nodiscard]] CliRun run_cli(const std::string& binary, const std::string& args,
                             const TempDir& tmp);

}  // namespace evg::test
