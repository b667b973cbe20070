// The inputs found while fuzzing the io readers (fuzz/regressions/, docs/reliability.md): each
// once crashed a reader, met undefined behaviour (seen under scripts/test --sanitize) or made it
// allocate what the file cannot hold. Each must be refused naming the file, and without
// allocating: a small file's claim of 2^31 cells or 10^8 views costs no memory.
#include "evg/test/fuzz_regressions.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "evg/io/calibration_io.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/io/ranges_io.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::io {
namespace {

using test::expect_refused_naming_it;
using test::fuzz_regressions;

long peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;
}

/// Runs `check` over every found input of `target`, then expects the peak memory of the
/// process to have grown by less than 256 MiB (none of these files holds more than 1 KiB).
template <class Check>
void each_found_input(const std::string& target, Check check) {
  const auto files = fuzz_regressions(target);
  ASSERT_FALSE(files.empty()) << "no inputs under fuzz/regressions/" << target;
  const long before = peak_rss_mib();
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    check(file);
  }
  EXPECT_LT(peak_rss_mib() - before, 256) << "a reader allocated what the header claimed";
}

/// `read_from` (a reader's stream entry point, the one the fuzzers drive) on the file's bytes
/// in memory: refused too, naming the name it is given.
template <class ReadFrom>
void expect_refused_from_memory(const std::string& file, ReadFrom read_from) {
  expect_refused_naming_it(file, [&](const std::string& name) {
    std::istringstream in(test::read_file(file), std::ios::in | std::ios::binary);
    return read_from(in, name);
  });
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

TEST(FuzzRegressions, GridAndColourFilesAreRefusedWithoutAllocatingTheirClaim) {
  each_found_input("grid", [](const std::string& file) {
    if (ends_with(file, ".evc")) {
      expect_refused_naming_it(file, read_colours);
      expect_refused_from_memory(file, read_colours_from);
    } else {
      expect_refused_naming_it(file, read_grid_f32);
      expect_refused_naming_it(file, read_grid_u8);
      expect_refused_from_memory(file, read_grid_f32_from);
      expect_refused_from_memory(file, read_grid_u8_from);
    }
  });
}

TEST(FuzzRegressions, RangesFilesAreRefusedWithoutAllocatingTheirClaim) {
  each_found_input("ranges", [](const std::string& file) {
    expect_refused_naming_it(file, read_ranges);
    expect_refused_from_memory(file, read_ranges_from);
  });
}

TEST(FuzzRegressions, CalibrationFilesAreRefusedNamingThem) {
  each_found_input("calibration", [](const std::string& file) {
    expect_refused_naming_it(file, read_calibration);
    expect_refused_from_memory(file, read_calibration_from);
  });
}

TEST(FuzzRegressions, DataSetFilesAreRefusedNamingThem) {
  // read_dataset() takes the data set's folder: each found dataset.json is copied into one.
  each_found_input("dataset", [](const std::string& file) {
    const test::TempDir dir;
    std::filesystem::copy_file(file, dir.file("dataset.json"));
    expect_refused_naming_it(dir.file("dataset.json"),
                             [&](const std::string&) { return read_dataset(dir.path()); });
    std::istringstream in(test::read_file(file), std::ios::in | std::ios::binary);
    expect_refused_naming_it(dir.file("dataset.json"),
                             [&](const std::string&) { return read_dataset_from(in, dir.path()); });
  });
}

}  // namespace
}  // namespace evg::io
