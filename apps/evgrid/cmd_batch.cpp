// evgrid batch: runs a manifest of evgrid jobs (one `simulate` or `export-training` command
// line per line) on the local cores, each job a child evgrid process. Resumable: a job whose
// output folder exists and whose line is recorded as finished is skipped; each job builds its
// folder under a staging name, so a killed job never leaves a half-written one, and stale
// staging folders of a job are removed before it runs again (docs/batch.md).
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/staged_output.hpp"
#include "terminal.hpp"

namespace fs = std::filesystem;

namespace evg::app {
namespace {

struct BatchArgs {
  std::string manifest, state;
  int jobs = 0;
  bool dry_run = false;
};

enum class JobState { kWaiting, kSkipped, kRunning, kDone, kFailed, kBlocked };

struct Job {
  int line = 0;
  std::string text;               ///< the line, tokens joined by one space
  std::vector<std::string> args;  ///< evgrid arguments
  std::string out;                ///< output folder (as written, relative to the manifest)
  std::string input;              ///< export-training: the data set it reads
  std::string id;                 ///< hash of text: names the marker and the log
  std::vector<std::size_t> deps;  ///< jobs whose output this one reads
  JobState state = JobState::kWaiting;
  pid_t pid = -1;
  std::chrono::steady_clock::time_point started;
  double seconds = 0, peak_mib = 0;
};

std::string fnv1a_hex(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string normal_path(const std::string& p) { return fs::path(p).lexically_normal().string(); }

std::vector<Job> read_manifest(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw IoError(path, "cannot read the manifest");
  std::vector<Job> jobs;
  std::map<std::string, std::size_t> by_out;
  std::string line;
  for (int number = 1; std::getline(f, line); ++number) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ss(line);
    Job j;
    for (std::string t; ss >> t;) j.args.push_back(t);
    if (j.args.empty()) continue;
    j.line = number;
    const std::string& cmd = j.args[0];
    if (cmd != "simulate" && cmd != "export-training")
      throw InputError(path, number, "command",
                       "'" + cmd + "': a batch job is `simulate ...` or `export-training ...`");
    for (std::size_t i = 1; i < j.args.size(); ++i) {
      if (j.args[i] == "--out" && i + 1 < j.args.size()) j.out = j.args[i + 1];
      if (j.args[i].rfind("--out=", 0) == 0) j.out = j.args[i].substr(6);
      if (j.args[i] == "--threads" || j.args[i].rfind("--threads=", 0) == 0)
        throw InputError(path, number, "--threads", "batch sets each job's threads itself");
    }
    if (j.out.empty()) throw InputError(path, number, "--out", "every job names its output folder");
    if (cmd == "export-training") {
      if (j.args.size() < 2 || j.args[1].rfind("--", 0) == 0)
        throw InputError(path, number, "dataset", "export-training needs the data set first");
      j.input = normal_path(j.args[1]);
    }
    for (std::size_t i = 0; i < j.args.size(); ++i) j.text += (i ? " " : "") + j.args[i];
    j.id = fnv1a_hex(j.text);
    const std::string key = normal_path(j.out);
    if (by_out.count(key))
      throw InputError(
          path, number, "--out",
          "'" + j.out + "' is also the output of line " + std::to_string(jobs[by_out[key]].line));
    by_out[key] = jobs.size();
    jobs.push_back(j);
  }
  for (auto& j : jobs)
    if (!j.input.empty() && by_out.count(j.input)) j.deps.push_back(by_out[j.input]);
  return jobs;
}

pid_t start_job(const Job& j, const fs::path& dir, const fs::path& log, int threads) {
  std::vector<std::string> args = j.args;
  if (args[0] == "simulate") {
    args.push_back("--threads");
    args.push_back(std::to_string(threads));
  }
  std::vector<char*> argv;
  static std::string self = "/proc/self/exe";
  std::string exe = fs::read_symlink(self).string();
  argv.push_back(exe.data());
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw Error("batch: cannot fork");
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(71);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execv(exe.c_str(), argv.data());
    _exit(72);
  }
  return pid;
}

const char* name(JobState s) {
  switch (s) {
    case JobState::kSkipped:
      return "skipped";
    case JobState::kDone:
      return "done";
    case JobState::kFailed:
      return "FAILED";
    case JobState::kBlocked:
      return "blocked";
    default:
      return "?";
  }
}

void run_batch(const BatchArgs& a) {
  // The job markers are the state a resumed batch reads: written at once, not at the end.
  const io::ImmediateWrites markers_now;
  std::vector<Job> jobs = read_manifest(a.manifest);
  const fs::path dir = fs::absolute(a.manifest).parent_path();
  const fs::path state = a.state.empty() ? fs::path(a.manifest + ".state") : fs::path(a.state);
  std::error_code ec;
  fs::create_directories(state, ec);
  if (ec) throw IoError(state.string(), "cannot create the batch state folder: " + ec.message());
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const int parallel = a.jobs > 0 ? a.jobs : cores;
  const int threads = std::max(1, cores / parallel);
  auto out_of = [&](const Job& j) { return dir / j.out; };
  auto marker = [&](const Job& j) { return state / (j.id + ".done"); };
  std::size_t finished = 0;
  for (auto& j : jobs) {
    if (fs::exists(marker(j)) && fs::is_directory(out_of(j))) {
      j.state = JobState::kSkipped;
      ++finished;
    }
  }
  std::printf("batch %s: %zu jobs, %zu finished before; %d at a time, %d thread%s each\n",
              a.manifest.c_str(), jobs.size(), finished, parallel, threads,
              threads == 1 ? "" : "s");
  if (a.dry_run) {
    for (const auto& j : jobs)
      std::printf("  line %d %s: %s\n", j.line, j.state == JobState::kSkipped ? "skip" : "run ",
                  j.text.c_str());
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  int running = 0;
  std::size_t settled = finished;
  std::fflush(stdout);
  while (settled < jobs.size()) {
    for (auto& j : jobs) {
      if (j.state != JobState::kWaiting || running >= parallel) continue;
      bool ready = true, blocked = false;
      for (std::size_t d : j.deps) {
        const JobState s = jobs[d].state;
        if (s == JobState::kFailed || s == JobState::kBlocked) blocked = true;
        if (s != JobState::kDone && s != JobState::kSkipped) ready = false;
      }
      if (blocked) {
        j.state = JobState::kBlocked;
        ++settled;
        std::printf("[%zu/%zu] blocked  line %d: %s (its input failed)\n", settled, jobs.size(),
                    j.line, j.text.c_str());
        continue;
      }
      if (!ready) continue;
      io::clean_stale_staging(out_of(j).string());
      fs::remove(marker(j), ec);
      j.started = std::chrono::steady_clock::now();
      j.pid = start_job(j, dir, state / (j.id + ".log"), threads);
      j.state = JobState::kRunning;
      ++running;
    }
    if (running == 0) {
      if (settled < jobs.size()) throw Error("batch: jobs wait on each other; nothing can run");
      break;
    }
    int status = 0;
    rusage usage{};
    const pid_t pid = wait4(-1, &status, 0, &usage);
    if (pid < 0) throw Error("batch: wait failed");
    for (auto& j : jobs) {
      if (j.pid != pid || j.state != JobState::kRunning) continue;
      --running;
      ++settled;
      j.seconds = seconds_since(j.started);
      j.peak_mib = usage.ru_maxrss / 1024.0;
      const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::is_directory(out_of(j));
      if (ok) {
        io::write_atomically(marker(j).string(),
                             [&](const std::string& tmp) { std::ofstream(tmp) << j.text << "\n"; });
        j.state = JobState::kDone;
      } else {
        j.state = JobState::kFailed;
      }
      std::printf("[%zu/%zu] %-7s  line %d: %s  (%.1f s, peak %.0f MiB%s%s)\n", settled,
                  jobs.size(), name(j.state), j.line, j.text.c_str(), j.seconds, j.peak_mib,
                  ok ? "" : ", log ", ok ? "" : (state / (j.id + ".log")).c_str());
      std::fflush(stdout);
    }
  }
  std::map<JobState, std::size_t> count;
  for (const auto& j : jobs) ++count[j.state];
  std::printf("batch: %zu done, %zu skipped, %zu failed, %zu blocked in %.1f s\n",
              count[JobState::kDone], count[JobState::kSkipped], count[JobState::kFailed],
              count[JobState::kBlocked], seconds_since(start));
  std::fflush(stdout);
  if (count[JobState::kFailed] + count[JobState::kBlocked] > 0) throw ExitStatus{1};
}

const RegisterCommand kBatch{
    {"batch", "Run a manifest of simulate / export-training jobs on the local cores (resumable)",
     [](CLI::App& sub) {
       auto a = std::make_shared<BatchArgs>();
       sub.add_option("manifest", a->manifest,
                      "one evgrid command line per line (paths relative to the manifest)")
           ->required();
       sub.add_option("--jobs", a->jobs, "jobs at a time (0: one per core)")->default_val(0);
       sub.add_option("--state", a->state,
                      "finished-job markers and logs (default MANIFEST.state)");
       sub.add_flag("--dry-run", a->dry_run, "list what would run and what is finished");
       sub.callback([a] { run_batch(*a); });
     }}};

}  // namespace
}  // namespace evg::app
