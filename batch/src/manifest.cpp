#include "evg/batch/manifest.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "evg/core/error.hpp"

namespace evg::batch {
namespace {

std::string normal_path(const std::string& p) {
  return std::filesystem::path(p).lexically_normal().string();
}

bool is_option(const std::string& arg, const char* name) {
  const std::string n = name;
  return arg == n || arg.rfind(n + "=", 0) == 0;
}

}  // namespace

std::string line_id(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;  // the FNV-1a 64 offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<ManifestJob> parse_manifest(std::istream& in, const std::string& name) {
  std::vector<ManifestJob> jobs;
  std::map<std::string, std::size_t> by_out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ss(line);
    ManifestJob j;
    for (std::string t; ss >> t;) j.args.push_back(t);
    if (j.args.empty()) continue;
    j.line = number;
    const std::string& cmd = j.args[0];
    if (cmd != "simulate" && cmd != "export-training")
      throw InputError(name, number, "command",
                       "'" + cmd + "': a batch job is `simulate ...` or `export-training ...`");
    for (std::size_t i = 1; i < j.args.size(); ++i) {
      if (j.args[i] == "--out" && i + 1 < j.args.size()) j.out = j.args[i + 1];
      if (j.args[i].rfind("--out=", 0) == 0) j.out = j.args[i].substr(6);
      if (is_option(j.args[i], "--threads"))
        throw InputError(name, number, "--threads", "batch sets each job's threads itself");
    }
    if (j.out.empty()) throw InputError(name, number, "--out", "every job names its output folder");
    if (cmd == "export-training") {
      if (j.args.size() < 2 || j.args[1].rfind("--", 0) == 0)
        throw InputError(name, number, "dataset", "export-training needs the data set first");
      j.input = normal_path(j.args[1]);
    }
    for (std::size_t i = 0; i < j.args.size(); ++i) j.text += (i ? " " : "") + j.args[i];
    j.id = line_id(j.text);
    const std::string key = normal_path(j.out);
    if (by_out.count(key))
      throw InputError(
          name, number, "--out",
          "'" + j.out + "' is also the output of line " + std::to_string(jobs[by_out[key]].line));
    by_out[key] = jobs.size();
    jobs.push_back(j);
  }
  for (auto& j : jobs)
    if (!j.input.empty() && by_out.count(j.input)) j.deps.push_back(by_out[j.input]);
  return jobs;
}

std::vector<ManifestJob> read_manifest(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw IoError(path, "cannot read the manifest");
  return parse_manifest(f, path);
}

std::size_t job_on_line(const std::vector<ManifestJob>& jobs, int line, const std::string& name) {
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (jobs[i].line == line) return i;
  throw InputError(name, line, "--line", "this line of the manifest holds no job");
}

}  // namespace evg::batch
