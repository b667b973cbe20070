#include "evg/batch/slurm_script.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <regex>
#include <sstream>

#include "evg/core/error.hpp"

namespace evg::batch {
namespace {

const char* const kOptions = "";  // command-line options name no file

void refuse_unless(bool ok, const std::string& key, const std::string& value,
                   const std::string& why) {
  if (!ok) throw InputError(kOptions, 0, key, "'" + value + "': " + why);
}

/// Stage of each unfinished job (0 for finished ones): 1 + the latest stage among the
/// unfinished jobs it reads.
std::vector<int> stages_of(const std::vector<ManifestJob>& jobs, const std::vector<bool>& finished,
                           const std::string& manifest) {
  std::vector<int> stage(jobs.size(), -1);  // -1 unknown, -2 being resolved
  std::function<int(std::size_t)> resolve = [&](std::size_t i) -> int {
    if (finished[i]) return 0;
    if (stage[i] == -2)
      throw InputError(manifest, jobs[i].line, "dataset",
                       "jobs read each other's output in a cycle");
    if (stage[i] >= 0) return stage[i];
    stage[i] = -2;
    int s = 1;
    for (std::size_t d : jobs[i].deps) s = std::max(s, resolve(d) + 1);
    return stage[i] = s;
  };
  for (std::size_t i = 0; i < jobs.size(); ++i) resolve(i);
  return stage;
}

std::string script_text(const SlurmArray& a, int stages, const SlurmPaths& p,
                        const SlurmOptions& o) {
  std::ostringstream s;
  const std::string manifest_name = std::filesystem::path(p.manifest).filename().string();
  std::string job_name = "evgrid-" + manifest_name;
  for (char& c : job_name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') c = '_';
  s << "#!/bin/bash\n"
    << "# Written by `evgrid batch " << manifest_name << " --slurm` (stage " << a.stage << " of "
    << stages << "): one array task per\n"
    << "# manifest line; each task runs exactly its line, as `evgrid batch` does on local cores\n"
    << "# (staged output folder, finished marker and log in the state folder).\n"
    << "#SBATCH --job-name=" << job_name << "\n"
    << "#SBATCH --array=0-" << a.lines.size() - 1 << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
    << "#SBATCH --output=" << p.state << "/slurm-%A_%a.out\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << "\n";
  if (!o.mem.empty()) s << "#SBATCH --mem=" << o.mem << "\n";
  s << "set -eu\n"
    << "lines=(";
  for (std::size_t i = 0; i < a.lines.size(); ++i) {
    if (i > 0) s << (i % 20 == 0 ? "\n       " : " ");
    s << a.lines[i];
  }
  s << ")  # the manifest line of each task\n"
    << "exec " << shell_quote(p.evgrid) << " batch " << shell_quote(p.manifest) << " --state "
    << shell_quote(p.state) << " --threads " << o.cpus_per_task
    << " --line \"${lines[$SLURM_ARRAY_TASK_ID]}\"\n";
  return s.str();
}

}  // namespace

void check_slurm_options(const SlurmOptions& o) {
  static const std::regex partition(R"([A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*)");
  static const std::regex time(
      R"((\d+|\d+:\d{1,2}|\d+:\d{1,2}:\d{1,2}|\d+-\d+|\d+-\d+:\d{1,2}|\d+-\d+:\d{1,2}:\d{1,2}|UNLIMITED|INFINITE))");
  static const std::regex mem(R"(\d+[KMGT]?)");
  if (!o.partition.empty())
    refuse_unless(std::regex_match(o.partition, partition), "--partition", o.partition,
                  "a partition name (or several, comma-separated) of letters, digits, . _ -");
  if (!o.time.empty())
    refuse_unless(std::regex_match(o.time, time), "--time", o.time,
                  "Slurm's time limit: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS");
  if (!o.mem.empty())
    refuse_unless(std::regex_match(o.mem, mem), "--mem", o.mem,
                  "memory per task in MiB, or with a unit: 500M, 4G");
  refuse_unless(o.cpus_per_task >= 1, "--cpus-per-task", std::to_string(o.cpus_per_task),
                "at least 1");
  refuse_unless(o.max_array_tasks >= 1, "--max-array-tasks", std::to_string(o.max_array_tasks),
                "at least 1");
}

std::vector<SlurmArray> slurm_arrays(const std::vector<ManifestJob>& jobs,
                                     const std::vector<bool>& finished, const SlurmPaths& paths,
                                     const SlurmOptions& options) {
  check_slurm_options(options);
  if (finished.size() != jobs.size()) throw Error("slurm_arrays: one finished flag per job");
  // an #SBATCH line ends at white space: the state folder (in --output) must hold none
  if (std::any_of(paths.state.begin(), paths.state.end(),
                  [](unsigned char c) { return std::isspace(c) || std::iscntrl(c); }))
    throw InputError(
        kOptions, 0, "--state",
        "'" + paths.state + "': a Slurm script's #SBATCH line cannot hold white space");
  const std::vector<int> stage = stages_of(jobs, finished, paths.manifest);
  const int stages = jobs.empty() ? 0 : *std::max_element(stage.begin(), stage.end());
  std::vector<SlurmArray> arrays;
  std::vector<std::size_t> previous_stage;
  for (int s = 1; s <= stages; ++s) {
    std::vector<int> lines;
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (stage[i] == s) lines.push_back(jobs[i].line);
    std::vector<std::size_t> this_stage;
    for (std::size_t first = 0; first < lines.size();
         first += std::size_t(options.max_array_tasks)) {
      SlurmArray a;
      a.stage = s;
      const std::size_t last = std::min(lines.size(), first + std::size_t(options.max_array_tasks));
      a.lines.assign(lines.begin() + long(first), lines.begin() + long(last));
      a.after = previous_stage;
      a.file = "slurm-" + std::to_string(arrays.size() + 1) + ".sbatch";
      this_stage.push_back(arrays.size());
      arrays.push_back(a);
    }
    previous_stage = this_stage;
  }
  for (auto& a : arrays) a.script = script_text(a, stages, paths, options);
  return arrays;
}

std::string line_ranges(const std::vector<int>& lines) {
  std::string out;
  for (std::size_t i = 0; i < lines.size();) {
    std::size_t j = i;
    while (j + 1 < lines.size() && lines[j + 1] == lines[j] + 1) ++j;
    if (!out.empty()) out += ",";
    out += std::to_string(lines[i]);
    if (j > i) out += "-" + std::to_string(lines[j]);
    i = j + 1;
  }
  return out;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string sbatch_job_id(const std::string& parsable_output) {
  static const std::regex id(R"(^\s*(\d+)(;\S*)?\s*$)");
  std::smatch m;
  // sbatch may print warnings first: the id is the last line
  std::string last;
  std::istringstream in(parsable_output);
  for (std::string line; std::getline(in, line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  if (!std::regex_match(last, m, id))
    throw Error("sbatch printed no job id: '" + parsable_output + "'");
  return m[1];
}

}  // namespace evg::batch
