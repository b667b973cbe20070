#pragma once
// Command-line tests on one quick hallway data set, simulated once per test suite.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::test {

/// Runs the evgrid binary under test with `args` in `tmp`.
inline CliRun evgrid(const std::string& args, const TempDir& tmp) {
  return run_cli(EVG_EVGRID, args, tmp);
}

/// A JSON file a command wrote, parsed.
inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// A fixture whose suite shares `dataset()`: `evgrid simulate scenes/hallway.scene --quick`.
class QuickHallwayCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir;
    const CliRun r =
        evgrid("simulate " + std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene --out " +
                   dataset() + " --quick --no-pictures",
               *tmp_);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  static std::string dataset() { return tmp_->file("ds"); }
  static inline TempDir* tmp_ = nullptr;
};

}  // namespace evg::test
