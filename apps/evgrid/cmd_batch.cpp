// evgrid batch: runs a manifest of evgrid jobs (one `simulate` or `export-training` command
// line per line) on the local cores, each job a child evgrid process, or submits it to Slurm
// as job arrays whose tasks each run one line (--line). Resumable: a job whose output folder
// exists and whose line is recorded as finished is skipped; each job builds its folder under a
// staging name, so a killed job never leaves a half-written one, and stale staging folders of a
// job are removed before it runs again (docs/batch.md).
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
#include <thread>
#include <utility>

#include "command.hpp"
#include "evg/batch/manifest.hpp"
#include "evg/batch/sbatch.hpp"
#include "evg/batch/slurm_script.hpp"
#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/staged_output.hpp"
#include "output_guard.hpp"
#include "terminal.hpp"

namespace fs = std::filesystem;

namespace evg::app {
namespace {

struct BatchArgs {
  std::string manifest, state;
  int jobs = 0, threads = 0, line = 0;
  bool dry_run = false, slurm = false;
  batch::SlurmOptions slurm_options;
};

// kOutside: a line that --line does not run (its state does not count)
enum class JobState { kWaiting, kSkipped, kRunning, kDone, kFailed, kBlocked, kOutside };

struct Job : batch::ManifestJob {
  explicit Job(batch::ManifestJob m) : batch::ManifestJob(std::move(m)) {}
  JobState state = JobState::kWaiting;
  pid_t pid = -1;
  std::chrono::steady_clock::time_point started;
  double seconds = 0, cpu_seconds = 0, peak_mib = 0;
};

/// Where one manifest's jobs run and keep their state.
struct Layout {
  fs::path dir;    ///< the manifest's folder: jobs run there
  fs::path state;  ///< markers, logs, Slurm scripts
  fs::path out(const Job& j) const { return dir / j.out; }
  fs::path marker(const Job& j) const { return state / (j.id + ".done"); }
  fs::path log(const Job& j) const { return state / (j.id + ".log"); }
  bool finished(const Job& j) const { return fs::exists(marker(j)) && fs::is_directory(out(j)); }
};

std::vector<Job> load(const BatchArgs& a, Layout& layout) {
  std::vector<Job> jobs;
  for (auto& m : batch::read_manifest(a.manifest)) jobs.emplace_back(std::move(m));
  layout.dir = fs::absolute(a.manifest).lexically_normal().parent_path();
  layout.state = fs::absolute(a.state.empty() ? a.manifest + ".state" : a.state).lexically_normal();
  std::error_code ec;
  fs::create_directories(layout.state, ec);
  if (ec)
    throw IoError(layout.state.string(), "cannot create the batch state folder: " + ec.message());
  for (auto& j : jobs)
    if (layout.finished(j)) j.state = JobState::kSkipped;
  return jobs;
}

std::string self_exe() { return fs::read_symlink("/proc/self/exe").string(); }

pid_t start_job(const Job& j, const Layout& layout, int threads) {
  std::vector<std::string> args = j.args;
  if (args[0] == "simulate") {
    args.push_back("--threads");
    args.push_back(std::to_string(threads));
  }
  std::string exe = self_exe();
  const std::string log = layout.log(j).string();
  std::vector<char*> argv;
  argv.push_back(exe.data());
  for (auto& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw Error("batch: cannot fork");
  if (pid == 0) {
    if (chdir(layout.dir.c_str()) != 0) _exit(71);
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

/// --line N: only that line runs; the others only matter as its inputs.
void keep_only_line(std::vector<Job>& jobs, int line, const std::string& manifest) {
  const std::vector<batch::ManifestJob> plain(jobs.begin(), jobs.end());
  const std::size_t target = batch::job_on_line(plain, line, manifest);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (i == target) continue;
    if (jobs[i].state != JobState::kSkipped) jobs[i].state = JobState::kOutside;
  }
}

void run_local(const BatchArgs& a) {
  // The job markers are the state a resumed batch reads: written at once, not at the end.
  const io::ImmediateWrites markers_now;
  Layout layout;
  std::vector<Job> jobs = load(a, layout);
  if (a.line > 0) keep_only_line(jobs, a.line, a.manifest);
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const int parallel = a.jobs > 0 ? a.jobs : cores;
  const int threads = a.threads > 0 ? a.threads : std::max(1, cores / parallel);
  auto counts = [&](JobState s) {
    return std::size_t(std::count_if(jobs.begin(), jobs.end(), [&](const Job& j) {
      return j.state == s && (a.line == 0 || j.line == a.line);
    }));
  };
  const std::size_t total = a.line > 0 ? 1 : jobs.size();
  const std::size_t finished = counts(JobState::kSkipped);
  if (a.line > 0)
    std::printf("batch %s line %d: %s\n", a.manifest.c_str(), a.line,
                finished ? "finished before" : "runs");
  else
    std::printf("batch %s: %zu jobs, %zu finished before; %d at a time, %d thread%s each\n",
                a.manifest.c_str(), jobs.size(), finished, parallel, threads,
                threads == 1 ? "" : "s");
  if (a.dry_run) {
    for (const auto& j : jobs)
      if (j.state != JobState::kOutside)
        std::printf("  line %d %s: %s\n", j.line, j.state == JobState::kSkipped ? "skip" : "run ",
                    j.text.c_str());
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  int running = 0;
  std::size_t settled = finished;
  std::fflush(stdout);
  while (settled < total) {
    for (auto& j : jobs) {
      if (j.state != JobState::kWaiting || running >= parallel) continue;
      bool ready = true, blocked = false;
      for (std::size_t d : j.deps) {
        const JobState s = jobs[d].state;
        if (s == JobState::kFailed || s == JobState::kBlocked || s == JobState::kOutside)
          blocked = true;
        if (s != JobState::kDone && s != JobState::kSkipped) ready = false;
      }
      if (blocked) {
        j.state = JobState::kBlocked;
        ++settled;
        std::printf("[%zu/%zu] blocked  line %d: %s (its input is not finished)\n", settled, total,
                    j.line, j.text.c_str());
        continue;
      }
      if (!ready) continue;
      io::clean_stale_staging(layout.out(j).string());
      std::error_code ec;
      fs::remove(layout.marker(j), ec);
      j.started = std::chrono::steady_clock::now();
      j.pid = start_job(j, layout, threads);
      j.state = JobState::kRunning;
      ++running;
    }
    if (running == 0) {
      if (settled < total) throw Error("batch: jobs wait on each other; nothing can run");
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
      j.cpu_seconds = double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                      1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
      j.peak_mib = usage.ru_maxrss / 1024.0;
      std::string why;  // empty: the job succeeded
      if (WIFSIGNALED(status))
        why = "killed by signal " + std::to_string(WTERMSIG(status));
      else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        why = "exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
      else if (!fs::is_directory(layout.out(j)))
        why = "exit 0 but no output folder";
      if (why.empty()) {
        io::write_atomically(layout.marker(j).string(),
                             [&](const std::string& tmp) { std::ofstream(tmp) << j.text << "\n"; });
        j.state = JobState::kDone;
      } else {
        j.state = JobState::kFailed;
        why = ", " + why + ", log " + layout.log(j).string();
      }
      std::printf("[%zu/%zu] %-7s  line %d: %s  (%.2f s, %.2f s CPU, peak %.0f MiB%s)\n", settled,
                  total, name(j.state), j.line, j.text.c_str(), j.seconds, j.cpu_seconds,
                  j.peak_mib, why.c_str());
      std::fflush(stdout);
    }
  }
  std::printf("batch: %zu done, %zu skipped, %zu failed, %zu blocked in %.1f s\n",
              counts(JobState::kDone), counts(JobState::kSkipped), counts(JobState::kFailed),
              counts(JobState::kBlocked), seconds_since(start));
  std::fflush(stdout);
  if (counts(JobState::kFailed) + counts(JobState::kBlocked) > 0) throw ExitStatus{1};
}

/// --slurm: writes one sbatch script per job array into the state folder and submits them.
void submit_slurm(const BatchArgs& a) {
  // The scripts must be in place before sbatch reads them, not when the command ends.
  const io::ImmediateWrites scripts_now;
  batch::check_slurm_options(a.slurm_options);
  Layout layout;
  std::vector<Job> jobs = load(a, layout);
  std::vector<batch::ManifestJob> lines;
  std::vector<bool> finished;
  for (const auto& j : jobs) {
    lines.push_back(j);
    finished.push_back(j.state == JobState::kSkipped);
  }
  const std::string manifest = fs::absolute(a.manifest).lexically_normal().string();
  const batch::SlurmPaths paths{self_exe(), manifest, layout.state.string()};
  const auto arrays = batch::slurm_arrays(lines, finished, paths, a.slurm_options);
  const std::size_t done = std::size_t(std::count(finished.begin(), finished.end(), true));
  std::printf("batch %s --slurm: %zu jobs, %zu finished before\n", a.manifest.c_str(), jobs.size(),
              done);
  if (arrays.empty()) {
    std::printf("nothing to submit: every job is finished\n");
    return;
  }
  std::vector<NamedPath> outputs;
  for (const auto& arr : arrays) outputs.push_back({"--state", (layout.state / arr.file).string()});
  refuse_outputs_over_inputs(outputs, {{"manifest", manifest}, {"evgrid", paths.evgrid}});
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(layout.state, ec)) {  // scripts of an older submit
    const std::string f = e.path().filename().string();
    if (f.rfind("slurm-", 0) == 0 && e.path().extension() == ".sbatch") fs::remove(e.path(), ec);
  }
  for (const auto& arr : arrays)
    io::write_atomically((layout.state / arr.file).string(),
                         [&](const std::string& tmp) { std::ofstream(tmp) << arr.script; });
  const std::string sbatch = a.dry_run ? "sbatch" : batch::find_on_path("sbatch");
  if (sbatch.empty())
    throw Error(
        "--slurm: no `sbatch` on PATH (run on a Slurm login node; Debian's slurm-client "
        "has it); the scripts are written in " +
        layout.state.string());
  std::vector<std::string> ids;
  for (const auto& arr : arrays) {
    const std::string script = (layout.state / arr.file).string();
    std::vector<std::string> after;
    for (std::size_t i : arr.after)
      after.push_back(a.dry_run ? "<job " + arrays[i].file + ">" : ids[i]);
    if (a.dry_run) {
      std::printf("\n%s (stage %d, lines %s):\n%s", script.c_str(), arr.stage,
                  batch::line_ranges(arr.lines).c_str(), arr.script.c_str());
      std::string dependency;
      for (const auto& id : after)
        dependency += (dependency.empty() ? " --dependency=afterok:" : ":") + id;
      std::printf("would run: sbatch --parsable%s %s\n", dependency.c_str(), script.c_str());
      ids.push_back(arr.file);
      continue;
    }
    std::string id;
    try {
      id = batch::sbatch_submit(sbatch, script, after);
    } catch (const Error& e) {
      std::string before;
      for (std::size_t i = 0; i < ids.size(); ++i)
        before += " " + arrays[i].file + " is job " + ids[i] + ";";
      throw Error(std::string(e.what()) +
                  (before.empty() ? "" : " (already submitted:" + before + ")"));
    }
    ids.push_back(id);
    std::printf("submitted %s as job %s: %zu task%s, manifest lines %s%s\n", arr.file.c_str(),
                id.c_str(), arr.lines.size(), arr.lines.size() == 1 ? "" : "s",
                batch::line_ranges(arr.lines).c_str(),
                after.empty() ? "" : ", after the jobs before it succeed");
  }
  if (a.dry_run) return;
  std::string all;
  for (const auto& id : ids) all += (all.empty() ? "" : ",") + id;
  std::printf(
      "follow it: squeue -j %s   (each task's output: %s/slurm-<job>_<task>.out, each "
      "job's log: %s/<line hash>.log)\n",
      all.c_str(), layout.state.c_str(), layout.state.c_str());
  std::printf(
      "afterwards: evgrid batch %s --dry-run lists what is finished; --slurm again "
      "submits only the rest\n",
      a.manifest.c_str());
}

const RegisterCommand kBatch{
    {"batch",
     "Run a manifest of simulate / export-training jobs on the local cores or as Slurm job "
     "arrays (resumable)",
     [](CLI::App& sub) {
       auto a = std::make_shared<BatchArgs>();
       sub.add_option("manifest", a->manifest,
                      "one evgrid command line per line (paths relative to the manifest)")
           ->required();
       sub.add_option("--jobs", a->jobs, "jobs at a time (0: one per core)")->default_val(0);
       sub.add_option("--threads", a->threads, "threads of each simulate job (0: cores / jobs)")
           ->default_val(0)
           ->check(CLI::NonNegativeNumber);
       sub.add_option("--state", a->state,
                      "finished-job markers and logs (default MANIFEST.state)");
       sub.add_flag("--dry-run", a->dry_run,
                    "list what would run and what is finished (--slurm: write the scripts, "
                    "show them, submit nothing)");
       auto* line = sub.add_option("--line", a->line, "run only the job on this manifest line")
                        ->check(CLI::PositiveNumber);
       auto* slurm = sub.add_flag("--slurm", a->slurm,
                                  "submit the unfinished lines to Slurm as job arrays (sbatch)")
                         ->excludes(line);
       auto& o = a->slurm_options;
       sub.add_option("--partition", o.partition, "--slurm: the partition")->needs(slurm);
       sub.add_option("--time", o.time, "--slurm: time limit of each task (e.g. 30, 2:00:00)")
           ->needs(slurm);
       sub.add_option("--mem", o.mem, "--slurm: memory of each task (e.g. 4G)")->needs(slurm);
       sub.add_option("--cpus-per-task", o.cpus_per_task,
                      "--slurm: cores of each task, the threads of its simulate job")
           ->default_val(1)
           ->needs(slurm);
       sub.add_option("--max-array-tasks", o.max_array_tasks,
                      "--slurm: tasks per job array at most (the cluster's MaxArraySize - 1)")
           ->default_val(1000)
           ->needs(slurm);
       sub.callback([a] { a->slurm ? submit_slurm(*a) : run_local(*a); });
     }}};

}  // namespace
}  // namespace evg::app
