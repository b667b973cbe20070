// Submitting with sbatch, against stand-in sbatch scripts: the arguments it gets (--parsable,
// afterok dependencies), the job id returned, a refusal quoted, and the PATH search.
#include "evg/batch/sbatch.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/test/temp_dir.hpp"

namespace {

std::string make_script(const evg::test::TempDir& tmp, const std::string& name,
                        const std::string& body) {
  const std::string path = tmp.file(name);
  std::ofstream(path) << "#!/bin/sh\n" << body;
  chmod(path.c_str(), 0755);
  return path;
}

std::string bytes(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(Sbatch, PassesParsableAndTheDependenciesAndReturnsTheJobId) {
  evg::test::TempDir tmp;
  const std::string args = tmp.file("args");
  const std::string sbatch = make_script(
      tmp, "sbatch", "echo \"$@\" > " + args + "\necho 'sbatch: warning: a note' >&2\necho 4242\n");
  EXPECT_EQ(evg::batch::sbatch_submit(sbatch, "/s/slurm-1.sbatch", {}), "4242");
  EXPECT_EQ(bytes(args), "--parsable /s/slurm-1.sbatch\n");
  EXPECT_EQ(evg::batch::sbatch_submit(sbatch, "/s/slurm-2.sbatch", {"11", "12"}), "4242");
  EXPECT_EQ(bytes(args), "--parsable --dependency=afterok:11:12 /s/slurm-2.sbatch\n");
}

TEST(Sbatch, ARefusalIsAnErrorQuotingWhatSbatchSaid) {
  evg::test::TempDir tmp;
  const std::string sbatch = make_script(
      tmp, "sbatch", "echo 'sbatch: error: invalid partition specified: nope' >&2\nexit 1\n");
  try {
    evg::batch::sbatch_submit(sbatch, "/s/slurm-1.sbatch", {});
    ADD_FAILURE() << "a refusal was taken for a submission";
  } catch (const evg::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("invalid partition specified: nope"), std::string::npos) << what;
    EXPECT_NE(what.find("exit 1"), std::string::npos) << what;
    EXPECT_NE(what.find("/s/slurm-1.sbatch"), std::string::npos) << what;
  }
  const std::string mute = make_script(tmp, "mute", "echo 'Submitted batch job'\n");
  EXPECT_THROW(evg::batch::sbatch_submit(mute, "/s/slurm-1.sbatch", {}), evg::Error);
}

TEST(Sbatch, FindsAnExecutableOnPathAndNothingWhereThereIsNone) {
  evg::test::TempDir tmp;
  const std::string sbatch = make_script(tmp, "sbatch", "exit 0\n");
  std::ofstream(tmp.file("plain")) << "not executable\n";
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  setenv("PATH", ("/nonexistent:" + tmp.path()).c_str(), 1);
  EXPECT_EQ(evg::batch::find_on_path("sbatch"), sbatch);
  EXPECT_EQ(evg::batch::find_on_path("plain"), "");
  setenv("PATH", "/nonexistent", 1);
  EXPECT_EQ(evg::batch::find_on_path("sbatch"), "");
  setenv("PATH", saved.c_str(), 1);
}

}  // namespace
