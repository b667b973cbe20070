#pragma once
// The inputs the fuzzers found (fuzz/regressions/<target>/, docs/reliability.md): each must be
// refused the way every bad file is, with an evg::Error naming it (exit 2), never a crash.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "evg/core/error.hpp"

namespace evg::test {

/// The files of fuzz/regressions/<target>/, sorted; a target's test asserts it has some.
[[nodiscard]] std::vector<std::string> fuzz_regressions(const std::string& target);

/// Expects `read(path)` to throw an evg::Error whose message names `path`.
template <class Read>
void expect_refused_naming_it(const std::string& path, Read read) {
  try {
    (void)read(path);
    ADD_FAILURE() << path << " was read without an error";
  } catch (const evg::Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace evg::test
