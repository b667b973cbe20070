// Transactional outputs (evg/io/staged_output.hpp): staged under names of their own run,
// published together or not at all, replacing an old output without a moment without a whole
// copy, and the staging of killed runs cleaned while that of live runs is left alone.
#include "evg/io/staged_output.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/test/temp_dir.hpp"

namespace {
namespace fs = std::filesystem;
using evg::IoError;
using evg::io::OutputTransaction;
using evg::io::StagingDir;
using evg::io::write_atomically;
using evg::test::TempDir;

void put(const std::string& path, const std::string& text) {
  write_atomically(path, [&](const std::string& tmp) { std::ofstream(tmp) << text; });
}

using evg::test::read_file;

std::size_t entries(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += !e.path().empty();
  return n;
}

/// A pid that is certainly not running: a child that has exited and been reaped.
long dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int status = 0;
  waitpid(pid, &status, 0);
  return pid;
}

TEST(StagedOutput, StagingNamesAreUniquePerRunAndKeepTheExtension) {
  const std::string a = evg::io::staging_name("/x/m.evg", true);
  const std::string b = evg::io::staging_name("/x/m.evg", true);
  EXPECT_NE(a, b);
  EXPECT_EQ(fs::path(a).extension(), ".evg");
  EXPECT_EQ(a.rfind("/x/.m.evg.partial-" + std::to_string(getpid()) + "-", 0), 0u) << a;
  const std::string d = evg::io::staging_name("/x/data/", false);
  EXPECT_EQ(d.rfind("/x/data.partial-" + std::to_string(getpid()) + "-", 0), 0u) << d;
}

TEST(StagedOutput, NothingAppearsBeforeCommitAndEverythingAfter) {
  TempDir tmp;
  {
    OutputTransaction tx;
    put(tmp.file("a.json"), "new a");
    put(tmp.file("b.json"), "new b");
    EXPECT_FALSE(fs::exists(tmp.file("a.json")));
    EXPECT_EQ(tx.staged_count(), 2u);
    EXPECT_EQ(read_file(tx.readable_path(tmp.file("a.json"))), "new a");
    tx.commit();
  }
  EXPECT_EQ(read_file(tmp.file("a.json")), "new a");
  EXPECT_EQ(read_file(tmp.file("b.json")), "new b");
  EXPECT_EQ(entries(tmp.path()), 2u);  // no staging left
}

TEST(StagedOutput, FailedCommandLeavesOldOutputsAndNothingNew) {
  TempDir tmp;
  put(tmp.file("grid.evg"), "old grid");
  try {
    OutputTransaction tx;
    put(tmp.file("grid.evg"), "new grid");
    put(tmp.file("nodir/model.json"), "model");  // the folder does not exist
    tx.commit();
    FAIL() << "writing into a missing folder succeeded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(tmp.file("grid.evg")), "old grid");
  EXPECT_EQ(entries(tmp.path()), 1u);
}

TEST(StagedOutput, ReplacesAnExistingFolderWhole) {
  TempDir tmp;
  const std::string out = tmp.file("ds");
  fs::create_directories(out + "/old_only");
  put(out + "/dataset.json", "old");
  {
    OutputTransaction tx;
    StagingDir s(out);
    put(s.path() + "/dataset.json", "new");
    s.commit();
    EXPECT_EQ(read_file(out + "/dataset.json"), "old");  // not yet: the transaction publishes
    tx.commit();
  }
  EXPECT_EQ(read_file(out + "/dataset.json"), "new");
  EXPECT_FALSE(fs::exists(out + "/old_only"));
  EXPECT_EQ(entries(tmp.path()), 1u);
}

TEST(StagedOutput, FolderMadeForAFailedCommandIsRemoved) {
  TempDir tmp;
  {
    OutputTransaction tx;
    evg::io::make_output_directories(tmp.file("pics/deeper"));
    put(tmp.file("pics/deeper/a.png"), "png");
    EXPECT_TRUE(fs::is_directory(tmp.file("pics/deeper")));
  }  // no commit: the command failed
  EXPECT_FALSE(fs::exists(tmp.file("pics")));
}

TEST(StagedOutput, AFailedPublishPutsTheEarlierOutputsBack) {
  TempDir tmp;
  put(tmp.file("a.txt"), "old a");
  put(tmp.file("c.txt"), "old c");
  OutputTransaction tx;
  put(tmp.file("a.txt"), "new a");
  put(tmp.file("b.txt"), "new b");
  tx.adopt(tmp.file("vanished.partial"), tmp.file("c.txt"));  // its staged copy is gone
  EXPECT_THROW(tx.commit(), IoError);
  EXPECT_EQ(read_file(tmp.file("a.txt")), "old a");
  EXPECT_FALSE(fs::exists(tmp.file("b.txt")));
  EXPECT_EQ(read_file(tmp.file("c.txt")), "old c");
  EXPECT_EQ(entries(tmp.path()), 2u);
}

TEST(StagedOutput, ImmediateWritesAreNotDeferred) {
  TempDir tmp;
  OutputTransaction tx;
  {
    const evg::io::ImmediateWrites now;
    put(tmp.file("checkpoint.json"), "state");
  }
  EXPECT_EQ(read_file(tmp.file("checkpoint.json")), "state");
  EXPECT_EQ(tx.staged_count(), 0u);
}

TEST(StagedOutput, StaleStagingOfADeadRunIsRemovedAndOfALiveRunKept) {
  TempDir tmp;
  const long dead = dead_pid();
  const std::string out = tmp.file("ds");
  fs::create_directories(out);
  const std::string stale_dir = out + ".partial-" + std::to_string(dead) + "-0badc0de";
  const std::string stale_file = tmp.file(".m.evg.partial-" + std::to_string(dead) + "-1.evg");
  const std::string live = out + ".partial-" + std::to_string(getppid()) + "-2";
  fs::create_directories(stale_dir + "/images");
  fs::create_directories(live);
  std::ofstream(stale_file) << "half";
  EXPECT_EQ(evg::io::clean_stale_staging(out), 1u);
  EXPECT_EQ(evg::io::clean_stale_staging(tmp.file("m.evg")), 1u);
  EXPECT_FALSE(fs::exists(stale_dir));
  EXPECT_FALSE(fs::exists(stale_file));
  EXPECT_TRUE(fs::exists(live));  // its run is alive: never touched
  EXPECT_TRUE(fs::exists(out));
}

TEST(StagedOutput, FolderMovedAsideByAKilledRunIsRestoredWhenTheOutputIsMissing) {
  TempDir tmp;
  const std::string out = tmp.file("ds");
  const std::string aside = out + ".old-" + std::to_string(dead_pid()) + "-3";
  fs::create_directories(aside);
  put(aside + "/dataset.json", "the only whole copy");
  EXPECT_EQ(evg::io::clean_stale_staging(out), 1u);
  EXPECT_EQ(read_file(out + "/dataset.json"), "the only whole copy");
  EXPECT_FALSE(fs::exists(aside));
}

TEST(StagedOutput, DebrisOfEarlierVersionsIsCleanedToo) {
  TempDir tmp;  // issue 16: kills left .partial, .old and .tmpPID debris that nothing cleaned
  const std::string out = tmp.file("ds");
  fs::create_directories(out);
  fs::create_directories(out + ".partial/images");
  fs::create_directories(out + ".old");
  EXPECT_EQ(evg::io::clean_stale_staging(out), 2u);
  const std::string temp = tmp.file(".m.evg.tmp" + std::to_string(dead_pid()) + ".evg");
  std::ofstream(temp) << "half";
  EXPECT_EQ(evg::io::clean_stale_staging(tmp.file("m.evg")), 1u);
  EXPECT_EQ(entries(tmp.path()), 1u);
}

TEST(StagedOutput, PublishExchangesSoTheOldVersionIsNeverGone) {
  TempDir tmp;
  const std::string out = tmp.file("ds"), staged = tmp.file("ds.partial-1-1");
  fs::create_directories(out);
  put(out + "/v", "old");
  fs::create_directories(staged);
  put(staged + "/v", "new");
  std::string aside;
  const evg::io::Publish how = evg::io::publish(staged, out, &aside);
  EXPECT_EQ(read_file(out + "/v"), "new");
  if (how == evg::io::Publish::kExchanged) {
    EXPECT_EQ(read_file(staged + "/v"), "old");
  }
  if (how == evg::io::Publish::kMovedAside) {
    EXPECT_EQ(read_file(aside + "/v"), "old");
  }
  EXPECT_NE(how, evg::io::Publish::kNew);
}

TEST(WriteAtomically, NamesAMissingFolderNotADiskFull) {
  TempDir tmp;
  try {
    put(tmp.file("nodir/x.json"), "x");
    FAIL();
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("does not exist"), std::string::npos) << what;
    EXPECT_EQ(what.find("disk full"), std::string::npos) << what;
  }
}

TEST(WriteAtomically, NamesAReadOnlyFolder) {
  if (geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders";
  TempDir tmp;
  fs::create_directories(tmp.file("ro"));
  fs::permissions(tmp.file("ro"), fs::perms::owner_read | fs::perms::owner_exec);
  try {
    put(tmp.file("ro/x.json"), "x");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("Permission denied"), std::string::npos) << e.what();
  }
  fs::permissions(tmp.file("ro"), fs::perms::owner_all);
}

}  // namespace
