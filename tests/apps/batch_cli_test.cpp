// evgrid batch from the outside: a manifest of quick worlds and an export runs on the local
// cores; the same line gives the same bytes; a second run skips what is finished; a batch
// killed mid-job leaves no half-written folder and the next run completes it; a failing job
// blocks the export that reads it and the batch exits 1; a bad manifest exits 2 naming the line.
#include <gtest/gtest.h>

#include <filesystem>

#include "batch_test_files.hpp"
#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"

namespace {
namespace fs = std::filesystem;

using evg::test::CliRun;

CliRun evgrid(const std::string& args, const evg::test::TempDir& tmp) {
  return evg::test::run_cli(EVG_EVGRID, args, tmp);
}

using evg::test::bytes;
using evg::test::sim_line;
using evg::test::write;

void expect_same_tree(const fs::path& a, const fs::path& b) {
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(bytes(e.path()), bytes(b / rel)) << rel << " differs";
    ++files;
  }
  EXPECT_GT(files, 20u);
}

TEST(BatchCli, RunsSkipsWhatIsFinishedAndGivesTheSameBytesForTheSameLine) {
  evg::test::TempDir tmp;
  const std::string manifest = tmp.file("jobs.txt");
  write(manifest, "# two worlds, an export of the first, the first again\n" + sim_line("w1", 1) +
                      sim_line("w2", 2) + "export-training w1 --out t1 --views 0-1\n" +
                      sim_line("w1_again", 1));
  CliRun r = evgrid("batch " + manifest + " --jobs 2", tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("4 done, 0 skipped, 0 failed"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(tmp.file("t1/stereo/cam0_cam1/v001/disp0.pfm")));
  expect_same_tree(tmp.file("w1"), tmp.file("w1_again"));

  r = evgrid("batch " + manifest, tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("0 done, 4 skipped"), std::string::npos) << r.output;

  fs::remove_all(tmp.file("t1"));  // a removed output runs again, alone
  r = evgrid("batch " + manifest, tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("1 done, 3 skipped"), std::string::npos) << r.output;
}

TEST(BatchCli, AKilledBatchLeavesNoHalfWrittenFolderAndTheNextRunFinishes) {
  evg::test::TempDir tmp;
  const std::string manifest = tmp.file("jobs.txt");
  write(manifest, sim_line("a", 1) + sim_line("b", 2) + "export-training a --out ta\n");
  // the batch and its jobs share a new process group; kill it whole once a job has begun
  // writing its staging folder (or after 20 s)
  const CliRun killed = evg::test::run_cli(
      "setsid",
      "--wait bash -c '" + std::string(EVG_EVGRID) + " batch " + manifest +
          " --jobs 2 & for i in $(seq 400); do ls -d " + tmp.path() +
          "/*.partial* >/dev/null 2>&1 && break; sleep 0.05; done; kill -KILL 0'",
      tmp);
  EXPECT_NE(killed.status, 0) << killed.output;
  std::string left;
  for (const auto& e : fs::directory_iterator(tmp.path()))
    left += " " + e.path().filename().string();
  std::printf("after the kill:%s\n", left.c_str());
  EXPECT_NE(left.find(".partial"), std::string::npos) << "killed before any job wrote";
  for (const char* out : {"a", "b", "ta"}) {
    if (fs::exists(tmp.file(out))) {  // only ever whole: renamed into place when complete
      EXPECT_TRUE(fs::exists(tmp.file(out) + (out[0] == 't' ? "/README" : "/dataset.json"))) << out;
    }
  }
  const CliRun r = evgrid("batch " + manifest, tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("0 failed, 0 blocked"), std::string::npos) << r.output;
  for (const auto& e : fs::directory_iterator(tmp.path()))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  EXPECT_TRUE(fs::exists(tmp.file("ta/README")));
}

TEST(BatchCli, AFailedJobBlocksWhatReadsItAndTheBatchExitsOne) {
  evg::test::TempDir tmp;
  const std::string manifest = tmp.file("jobs.txt");
  write(manifest, "simulate " + tmp.file("missing.scene") + " --out bad --quick\n" +
                      "export-training bad --out tbad\n");
  const CliRun r = evgrid("batch " + manifest, tmp);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("0 done, 0 skipped, 1 failed, 1 blocked"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("bad")));
  EXPECT_FALSE(fs::exists(tmp.file("tbad")));
}

TEST(BatchCli, ABadManifestExitsTwoNamingTheLine) {
  evg::test::TempDir tmp;
  const std::string manifest = tmp.file("jobs.txt");
  write(manifest, sim_line("x", 1) + "map x --out m.evg\n");
  CliRun r = evgrid("batch " + manifest, tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("jobs.txt"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2"), std::string::npos) << r.output;
  write(manifest, sim_line("x", 1) + sim_line("x", 2));
  r = evgrid("batch " + manifest, tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("line 1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("x")));
}

}  // namespace
