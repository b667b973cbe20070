// Command-line mistakes are user errors like any other (issue 16: they exited 105-114, and an
// unknown subcommand was not named): exit 2 with a message naming the word; help stays exit 0.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "evg/test/cli_run.hpp"
#include "evg/test/temp_dir.hpp"

namespace {

using evg::test::CliRun;
using evg::test::TempDir;

CliRun evgrid(const std::string& args, const TempDir& tmp) {
  return evg::test::run_cli(EVG_EVGRID, args, tmp);
}

TEST(CommandLineErrors, AnUnknownSubcommandExitsTwoNamingIt) {
  TempDir tmp;
  const CliRun r = evgrid("frobnicate", tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("frobnicate"), std::string::npos) << r.output;
}

TEST(CommandLineErrors, AMissingRequiredOptionExitsTwoNamingIt) {
  TempDir tmp;
  const CliRun r = evgrid("map " + tmp.file("q"), tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
}

TEST(CommandLineErrors, AnUnknownOptionExitsTwoNamingIt) {
  TempDir tmp;
  const CliRun r = evgrid("export " + tmp.file("m.evg") + " --plyy x", tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--plyy"), std::string::npos) << r.output;
}

TEST(CommandLineErrors, ANegativeSeedIsRefusedNotWrapped) {
  TempDir tmp;
  const CliRun r = evgrid(std::string("simulate ") + EVG_SOURCE_DIR +
                              "/scenes/hallway.scene --quick --seed -5 --out " + tmp.file("ds"),
                          tmp);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--seed"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("ds")));
}

TEST(CommandLineErrors, HelpAndVersionStillExitZero) {
  TempDir tmp;
  EXPECT_EQ(evgrid("--help", tmp).status, 0);
  EXPECT_EQ(evgrid("map --help", tmp).status, 0);
  EXPECT_EQ(evgrid("--version", tmp).status, 0);
}

}  // namespace
