#include "evg/batch/sbatch.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "evg/batch/slurm_script.hpp"
#include "evg/core/error.hpp"

namespace evg::batch {
namespace {

struct Finished {
  int status = -1;  ///< exit status, -1 when killed by a signal
  std::string out, err;
};

std::string read_all(int fd) {
  std::string s;
  char buf[4096];
  for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;) s.append(buf, std::size_t(n));
  return s;
}

/// Runs argv[0] with stdout and stderr captured. stderr goes to a temporary file, so that a
/// child that fills one pipe while we drain the other cannot stall.
Finished run_captured(std::vector<std::string> argv) {
  int out[2];
  if (pipe(out) != 0) throw Error("sbatch: cannot make a pipe");
  std::FILE* err = std::tmpfile();
  if (!err) throw Error("sbatch: cannot make a temporary file");
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw Error("sbatch: cannot fork");
  if (pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    dup2(fileno(err), STDERR_FILENO);
    close(out[0]);
    close(out[1]);
    execv(args[0], args.data());
    _exit(127);
  }
  close(out[1]);
  Finished f;
  f.out = read_all(out[0]);
  close(out[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  f.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::rewind(err);
  f.err = read_all(fileno(err));
  std::fclose(err);
  return f;
}

}  // namespace

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

std::string sbatch_submit(const std::string& sbatch, const std::string& script,
                          const std::vector<std::string>& after) {
  std::vector<std::string> argv = {sbatch, "--parsable"};
  if (!after.empty()) {
    std::string dep = "--dependency=afterok";
    for (const auto& id : after) dep += ":" + id;
    argv.push_back(dep);
  }
  argv.push_back(script);
  const Finished f = run_captured(argv);
  if (f.status != 0) {
    std::string why = f.err.empty() ? f.out : f.err;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    throw Error("sbatch refused " + script + " (exit " + std::to_string(f.status) +
                (why.empty() ? ")" : "): " + why));
  }
  return sbatch_job_id(f.out);
}

}  // namespace evg::batch
