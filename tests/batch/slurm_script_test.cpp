// The Slurm job-array scripts of a manifest: the whole text for a known manifest, which lines
// they hold (finished ones left out), the stages of jobs that read other jobs' outputs, arrays
// split at the size limit, and the options and paths refused.
#include "evg/batch/slurm_script.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "evg/core/error.hpp"

namespace {

using evg::batch::ManifestJob;
using evg::batch::SlurmOptions;
using evg::batch::SlurmPaths;

std::vector<ManifestJob> parse(const std::string& text) {
  std::istringstream in(text);
  return evg::batch::parse_manifest(in, "/data/jobs.txt");
}

std::string sim(const std::string& out, int seed) {
  return "simulate scenes/hallway.scene --out " + out + " --quick --seed " + std::to_string(seed) +
         "\n";
}

const SlurmPaths kPaths{"/opt/evgrid/bin/evgrid", "/data/jobs.txt", "/data/jobs.txt.state"};

TEST(SlurmScript, OneArrayTaskPerUnfinishedLineInAKnownScript) {
  const auto jobs = parse("# four quick worlds\n" + sim("w/s1", 1) + sim("w/s2", 2) +
                          sim("w/s3", 3) + sim("w/s4", 4));
  SlurmOptions o;
  o.partition = "short";
  o.time = "0:10:00";
  o.mem = "4G";
  o.cpus_per_task = 2;
  const auto arrays = evg::batch::slurm_arrays(jobs, {false, true, false, false}, kPaths, o);
  ASSERT_EQ(arrays.size(), 1u);
  EXPECT_EQ(arrays[0].file, "slurm-1.sbatch");
  EXPECT_EQ(arrays[0].lines, (std::vector<int>{2, 4, 5}));
  EXPECT_TRUE(arrays[0].after.empty());
  EXPECT_EQ(arrays[0].script,
            "#!/bin/bash\n"
            "# Written by `evgrid batch jobs.txt --slurm` (stage 1 of 1): one array task per\n"
            "# manifest line; each task runs exactly its line, as `evgrid batch` does on local "
            "cores\n"
            "# (staged output folder, finished marker and log in the state folder).\n"
            "#SBATCH --job-name=evgrid-jobs.txt\n"
            "#SBATCH --array=0-2\n"
            "#SBATCH --ntasks=1\n"
            "#SBATCH --cpus-per-task=2\n"
            "#SBATCH --output=/data/jobs.txt.state/slurm-%A_%a.out\n"
            "#SBATCH --partition=short\n"
            "#SBATCH --time=0:10:00\n"
            "#SBATCH --mem=4G\n"
            "set -eu\n"
            "lines=(2 4 5)  # the manifest line of each task\n"
            "exec '/opt/evgrid/bin/evgrid' batch '/data/jobs.txt' --state "
            "'/data/jobs.txt.state' --threads 2 --line \"${lines[$SLURM_ARRAY_TASK_ID]}\"\n");
}

TEST(SlurmScript, DefaultOptionsLeaveTheClusterDefaultsAndEverythingFinishedSubmitsNothing) {
  const auto jobs = parse(sim("a", 1) + sim("b", 2));
  const auto arrays = evg::batch::slurm_arrays(jobs, {false, false}, kPaths, {});
  ASSERT_EQ(arrays.size(), 1u);
  const std::string& s = arrays[0].script;
  EXPECT_NE(s.find("#SBATCH --array=0-1\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --cpus-per-task=1\n"), std::string::npos);
  EXPECT_NE(s.find(" --threads 1 "), std::string::npos);
  for (const char* absent : {"--partition", "--time", "--mem"})
    EXPECT_EQ(s.find(absent), std::string::npos) << absent;
  EXPECT_TRUE(evg::batch::slurm_arrays(jobs, {true, true}, kPaths, {}).empty());
}

TEST(SlurmScript, AnExportOfAnUnfinishedWorldWaitsForTheArrayBeforeIt) {
  const auto jobs = parse(sim("w1", 1) + sim("w2", 2) + "export-training w1 --out t1\n" +
                          "export-training w2 --out t2\n");
  auto arrays = evg::batch::slurm_arrays(jobs, {false, true, false, false}, kPaths, {});
  ASSERT_EQ(arrays.size(), 2u);
  EXPECT_EQ(arrays[0].lines, (std::vector<int>{1, 4}));  // t2 reads the finished w2
  EXPECT_EQ(arrays[1].lines, std::vector<int>{3});
  EXPECT_EQ(arrays[1].stage, 2);
  EXPECT_EQ(arrays[1].file, "slurm-2.sbatch");
  EXPECT_EQ(arrays[1].after, std::vector<std::size_t>{0});
  EXPECT_NE(arrays[1].script.find("(stage 2 of 2)"), std::string::npos);
  // with the world finished too, the export runs in the first array
  arrays = evg::batch::slurm_arrays(jobs, {true, true, false, false}, kPaths, {});
  ASSERT_EQ(arrays.size(), 1u);
  EXPECT_EQ(arrays[0].lines, (std::vector<int>{3, 4}));
}

TEST(SlurmScript, AStageLongerThanTheArrayLimitIsSplitAndTheNextStageWaitsForAllItsParts) {
  const auto jobs = parse(sim("a", 1) + sim("b", 2) + sim("c", 3) + sim("d", 4) + sim("e", 5) +
                          "export-training e --out te\n");
  SlurmOptions o;
  o.max_array_tasks = 2;
  const auto arrays = evg::batch::slurm_arrays(jobs, std::vector<bool>(6, false), kPaths, o);
  ASSERT_EQ(arrays.size(), 4u);
  EXPECT_EQ(arrays[0].lines, (std::vector<int>{1, 2}));
  EXPECT_EQ(arrays[1].lines, (std::vector<int>{3, 4}));
  EXPECT_EQ(arrays[2].lines, std::vector<int>{5});
  EXPECT_NE(arrays[2].script.find("#SBATCH --array=0-0\n"), std::string::npos);
  EXPECT_EQ(arrays[3].lines, std::vector<int>{6});
  EXPECT_EQ(arrays[3].after, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(arrays[3].file, "slurm-4.sbatch");
}

TEST(SlurmScript, ALongArrayBreaksItsLineListIntoRowsOfTwenty) {
  std::string text;
  for (int i = 1; i <= 25; ++i) text += sim("w" + std::to_string(i), i);
  const auto arrays =
      evg::batch::slurm_arrays(parse(text), std::vector<bool>(25, false), kPaths, {});
  ASSERT_EQ(arrays.size(), 1u);
  EXPECT_NE(arrays[0].script.find("lines=(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20\n"
                                  "       21 22 23 24 25)  # the manifest line of each task\n"),
            std::string::npos)
      << arrays[0].script;
}

TEST(SlurmScript, JobsThatReadEachOtherInACycleAreRefused) {
  const auto jobs = parse("export-training b --out a\nexport-training a --out b\n");
  EXPECT_THROW(evg::batch::slurm_arrays(jobs, {false, false}, kPaths, {}), evg::InputError);
}

void expect_option_refused(const SlurmOptions& o, const std::string& key) {
  try {
    evg::batch::check_slurm_options(o);
    ADD_FAILURE() << "accepted a bad " << key;
  } catch (const evg::InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST(SlurmScript, RefusesOptionsSlurmWouldNotTakeOrThatWouldBreakAScriptLine) {
  SlurmOptions o;
  for (const char* good : {"30", "10:00", "2:00:00", "1-0", "1-12:00", "2-00:00:00", "UNLIMITED"}) {
    o.time = good;
    EXPECT_NO_THROW(evg::batch::check_slurm_options(o)) << good;
  }
  for (const char* bad : {"1h", "10:00\n#SBATCH --x", "-5", "1:2:3:4"}) {
    o.time = bad;
    expect_option_refused(o, "--time");
  }
  o = {};
  o.partition = "gpu,short";
  EXPECT_NO_THROW(evg::batch::check_slurm_options(o));
  o.partition = "short queue";
  expect_option_refused(o, "--partition");
  o = {};
  o.mem = "4GB";
  expect_option_refused(o, "--mem");
  o = {};
  o.cpus_per_task = 0;
  expect_option_refused(o, "--cpus-per-task");
  o = {};
  o.max_array_tasks = 0;
  expect_option_refused(o, "--max-array-tasks");
  // slurm_arrays checks them too, and the state folder names the #SBATCH --output line
  o = {};
  o.time = "1h";
  const auto jobs = parse(sim("a", 1));
  EXPECT_THROW(evg::batch::slurm_arrays(jobs, {false}, kPaths, o), evg::InputError);
  SlurmPaths spaced = kPaths;
  spaced.state = "/data/my jobs.state";
  try {
    evg::batch::slurm_arrays(jobs, {false}, spaced, {});
    ADD_FAILURE() << "accepted a state folder with a space";
  } catch (const evg::InputError& e) {
    EXPECT_EQ(e.key(), "--state");
  }
}

TEST(SlurmScript, LineRangesShellQuotesAndJobIds) {
  EXPECT_EQ(evg::batch::line_ranges({2, 3, 4, 7, 9, 10}), "2-4,7,9-10");
  EXPECT_EQ(evg::batch::line_ranges({5}), "5");
  EXPECT_EQ(evg::batch::line_ranges({}), "");
  EXPECT_EQ(evg::batch::shell_quote("/a b/it's"), "'/a b/it'\\''s'");
  EXPECT_EQ(evg::batch::sbatch_job_id("1234\n"), "1234");
  EXPECT_EQ(evg::batch::sbatch_job_id("77;cluster2\n"), "77");
  EXPECT_EQ(evg::batch::sbatch_job_id("sbatch: warning: no --time\n88\n"), "88");
  EXPECT_THROW(evg::batch::sbatch_job_id("Submitted batch job\n"), evg::Error);
  EXPECT_THROW(evg::batch::sbatch_job_id(""), evg::Error);
}

}  // namespace
