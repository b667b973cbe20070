// The batch manifest: jobs, their line numbers, hashes and dependencies, and the lines refused.
#include "evg/batch/manifest.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "evg/core/error.hpp"

namespace {

using evg::batch::ManifestJob;

std::vector<ManifestJob> parse(const std::string& text) {
  std::istringstream in(text);
  return evg::batch::parse_manifest(in, "jobs.txt");
}

TEST(Manifest, ReadsJobsWithTheirLineNumbersAndSkipsCommentsAndBlankLines) {
  const auto jobs = parse(
      "# two worlds and an export\n"
      "simulate  scenes/h.scene --out w/s1   --quick --seed 1\n"
      "\n"
      "simulate scenes/h.scene --out=w/s2 --quick --seed 2  # the second\n"
      "export-training ./w/s1 --out t/s1\n");
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs[0].line, 2);
  EXPECT_EQ(jobs[1].line, 4);
  EXPECT_EQ(jobs[2].line, 5);
  EXPECT_EQ(jobs[0].text, "simulate scenes/h.scene --out w/s1 --quick --seed 1");
  EXPECT_EQ(jobs[0].out, "w/s1");
  EXPECT_EQ(jobs[1].out, "w/s2");
  EXPECT_EQ(jobs[1].text, "simulate scenes/h.scene --out=w/s2 --quick --seed 2");
  EXPECT_EQ(jobs[2].input, "w/s1");
  EXPECT_EQ(jobs[2].deps, std::vector<std::size_t>{0});
  EXPECT_TRUE(jobs[0].deps.empty());
  EXPECT_EQ(jobs[0].id, evg::batch::line_id(jobs[0].text));
  EXPECT_NE(jobs[0].id, jobs[1].id);
}

TEST(Manifest, LineIdIsSixtyFourBitFnv1a) {
  // the published FNV-1a 64 test values
  EXPECT_EQ(evg::batch::line_id(""), "cbf29ce484222325");
  EXPECT_EQ(evg::batch::line_id("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(evg::batch::line_id("foobar"), "85944171f73967e8");
}

void expect_refused(const std::string& text, int line, const std::string& key) {
  try {
    parse(text);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const evg::InputError& e) {
    EXPECT_EQ(e.file(), "jobs.txt");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST(Manifest, RefusesBadLinesNamingTheLineAndKey) {
  const std::string ok = "simulate a.scene --out x\n";
  expect_refused(ok + "map x --out m.evg\n", 2, "command");
  expect_refused(ok + "simulate a.scene --quick\n", 2, "--out");
  expect_refused(ok + "simulate a.scene --out y --threads 4\n", 2, "--threads");
  expect_refused(ok + "simulate a.scene --out y --threads=4\n", 2, "--threads");
  expect_refused(ok + "export-training --out t\n", 2, "dataset");
  expect_refused(ok + "\nsimulate b.scene --out ./x\n", 3, "--out");
}

TEST(Manifest, FindsTheJobOnALineAndRefusesALineWithoutOne) {
  const auto jobs = parse("# c\nsimulate a.scene --out x\n\nsimulate b.scene --out y\n");
  EXPECT_EQ(evg::batch::job_on_line(jobs, 2, "jobs.txt"), 0u);
  EXPECT_EQ(evg::batch::job_on_line(jobs, 4, "jobs.txt"), 1u);
  for (int line : {1, 3, 5})
    EXPECT_THROW(evg::batch::job_on_line(jobs, line, "jobs.txt"), evg::InputError);
}

TEST(Manifest, AMissingFileIsAnIoError) {
  EXPECT_THROW(evg::batch::read_manifest("/nonexistent/jobs.txt"), evg::IoError);
}

}  // namespace
