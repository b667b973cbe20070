#include "evg/test/cli_run.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace evg::test {

CliRun run_cli(const std::string& binary, const std::string& args, const TempDir& tmp) {
  const std::string log = tmp.file("log.txt");
  const std::string cmd = binary + " " + args + " > '" + log + "' 2>&1";
  const int raw = std::system(cmd.c_str());
  CliRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(log);
  std::ostringstream s;
  s << in.rdbuf();
  r.output = s.str();
  return r;
}

}  // namespace evg::test
