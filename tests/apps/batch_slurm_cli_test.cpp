// evgrid batch --line and --slurm from the outside, with stand-in sbatch scripts on PATH (the
// real single-node Slurm run is tests/apps/batch_slurm_single_node_test.sh): --line runs exactly
// one line; --slurm writes the job-array scripts into the state folder, submits them in stage
// order with afterok dependencies, prints the job ids and how to follow them, and skips finished
// lines; no sbatch on PATH or an sbatch that refuses exit 2 with a clear message.
#include <gtest/gtest.h>

#include <filesystem>

#include "batch_test_files.hpp"
#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"

namespace {
namespace fs = std::filesystem;

using evg::test::CliRun;

using evg::test::bytes;
using evg::test::sim_line;
using evg::test::write;

/// evgrid with PATH set to `path` (the stand-in sbatch's folder, or none).
CliRun evgrid_with_path(const std::string& path, const std::string& args,
                        const evg::test::TempDir& tmp) {
  return evg::test::run_cli("env", "PATH=" + path + " " + EVG_EVGRID + " " + args, tmp);
}

/// A stand-in sbatch that records its arguments and runs every task of the array in place,
/// one after another, as a one-core cluster would, then prints a job id (101, 102, ...).
std::string fake_sbatch_dir(const evg::test::TempDir& tmp) {
  const std::string dir = tmp.file("fakebin");
  fs::create_directories(dir);
  write(dir + "/sbatch",
        "#!/bin/bash\n"
        "echo \"$*\" >> " +
            tmp.file("sbatch.args") +
            "\n"
            "script=\"${@: -1}\"\n"
            "last=$(sed -n 's/^#SBATCH --array=0-//p' \"$script\")\n"
            "for i in $(seq 0 \"$last\"); do SLURM_ARRAY_TASK_ID=$i bash \"$script\" >> " +
            tmp.file("tasks.out") +
            " 2>&1; done\n"
            "echo $((100 + $(wc -l < " +
            tmp.file("sbatch.args") + ")))\n");
  fs::permissions(dir + "/sbatch", fs::perms::owner_all);
  return dir + ":/usr/bin:/bin";
}

TEST(BatchSlurmCli, LineRunsExactlyThatLineAndThenFindsItFinished) {
  evg::test::TempDir tmp;
  const std::string manifest = tmp.file("jobs.txt");
  write(manifest, "# one world of two\n" + sim_line("w1", 1) + sim_line("w2", 2));
  CliRun r = evg::test::run_cli(EVG_EVGRID, "batch " + manifest + " --line 3 --threads 1", tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("1 done, 0 skipped, 0 failed"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(tmp.file("w2/dataset.json")));
  EXPECT_FALSE(fs::exists(tmp.file("w1")));
  r = evg::test::run_cli(EVG_EVGRID, "batch " + manifest + " --line 3", tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("0 done, 1 skipped"), std::string::npos) << r.output;
  r = evg::test::run_cli(EVG_EVGRID, "batch " + manifest + " --line 1", tmp);  // a comment
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("jobs.txt:1"), std::string::npos) << r.output;
  // an export whose world is not finished is blocked, not run
  write(manifest, sim_line("w3", 3) + "export-training w3 --out t3\n");
  r = evg::test::run_cli(EVG_EVGRID, "batch " + manifest + " --line 2", tmp);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("blocked"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("t3")));
}

TEST(BatchSlurmCli, SubmitsStagesWithDependenciesRunsEachLineAndSkipsWhatIsFinished) {
  evg::test::TempDir tmp;
  const std::string manifest = tmp.file("jobs.txt");
  write(manifest,
        sim_line("w1", 1) + sim_line("w2", 2) + "export-training w1 --out t1 --views 0\n");
  const std::string path = fake_sbatch_dir(tmp);
  CliRun r =
      evgrid_with_path(path, "batch " + manifest + " --slurm --time 10 --partition short", tmp);
  ASSERT_EQ(r.status, 0) << r.output << bytes(tmp.file("tasks.out"));
  EXPECT_NE(r.output.find("submitted slurm-1.sbatch as job 101: 2 tasks, manifest lines 1-2"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("submitted slurm-2.sbatch as job 102: 1 task, manifest lines 3"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("squeue -j 101,102"), std::string::npos) << r.output;
  const std::string state = tmp.file("jobs.txt.state");
  EXPECT_EQ(bytes(tmp.file("sbatch.args")), "--parsable " + state + "/slurm-1.sbatch\n" +
                                                "--parsable --dependency=afterok:101 " + state +
                                                "/slurm-2.sbatch\n");
  const std::string script = bytes(state + "/slurm-1.sbatch");
  EXPECT_NE(script.find("#SBATCH --partition=short\n#SBATCH --time=10\n"), std::string::npos)
      << script;
  EXPECT_TRUE(fs::exists(tmp.file("w1/dataset.json")));
  EXPECT_TRUE(fs::exists(tmp.file("w2/dataset.json")));
  EXPECT_TRUE(fs::exists(tmp.file("t1/README"))) << bytes(tmp.file("tasks.out"));

  // finished lines are not submitted again; a removed output is
  fs::remove_all(tmp.file("w2"));
  r = evgrid_with_path(path, "batch " + manifest + " --slurm", tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("3 jobs, 2 finished before"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("as job 103: 1 task, manifest lines 2"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(state + "/slurm-2.sbatch")) << "a script of the older submission";
  r = evgrid_with_path(path, "batch " + manifest + " --slurm", tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("nothing to submit"), std::string::npos) << r.output;
}

TEST(BatchSlurmCli, NoSbatchOrARefusingSbatchExitsTwoAndADryRunSubmitsNothing) {
  evg::test::TempDir tmp;
  const std::string manifest = tmp.file("jobs.txt");
  write(manifest, sim_line("w1", 1));
  CliRun r = evgrid_with_path("/nonexistent", "batch " + manifest + " --slurm", tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no `sbatch` on PATH"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(tmp.file("jobs.txt.state/slurm-1.sbatch")));

  r = evgrid_with_path("/nonexistent", "batch " + manifest + " --slurm --dry-run", tmp);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("#SBATCH --array=0-0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("would run: sbatch --parsable"), std::string::npos) << r.output;

  const std::string bin = tmp.file("refusing");
  fs::create_directories(bin);
  write(bin + "/sbatch",
        "#!/bin/sh\necho 'sbatch: error: invalid partition specified: x' >&2\nexit 1\n");
  fs::permissions(bin + "/sbatch", fs::perms::owner_all);
  r = evgrid_with_path(bin, "batch " + manifest + " --slurm --partition x", tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("sbatch refused"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("invalid partition specified: x"), std::string::npos) << r.output;

  r = evgrid_with_path(bin, "batch " + manifest + " --slurm --time 1h", tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--time"), std::string::npos) << r.output;
  r = evgrid_with_path(bin, "batch " + manifest + " --partition x", tmp);  // needs --slurm
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(tmp.file("w1")));
}

}  // namespace
