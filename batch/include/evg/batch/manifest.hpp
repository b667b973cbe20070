#pragma once
// A batch manifest: one evgrid command line per line (`simulate ...` or `export-training ...`),
// each naming its output folder with --out; `#` starts a comment. Paths are relative to the
// manifest's folder. A job is a pure function of its line, so the line's hash names its
// finished-marker and its log (docs/batch.md).
#include <cstddef>
#include <istream>
#include <string>
#include <vector>

namespace evg::batch {

struct ManifestJob {
  int line = 0;                   ///< line number in the manifest, from 1
  std::string text;               ///< the line, tokens joined by one space
  std::vector<std::string> args;  ///< evgrid arguments
  std::string out;                ///< output folder (as written, relative to the manifest)
  std::string input;              ///< export-training: the data set it reads (normalised)
  std::string id;                 ///< line_id(text): names the marker and the log
  std::vector<std::size_t> deps;  ///< indices of the jobs whose output this one reads
};

/// The jobs of a manifest; `name` is the file named in errors. Throws evg::InputError naming the
/// line for an unknown command, a missing --out, a --threads (the batch sets it), an
/// export-training without its data set, or two lines with one output.
std::vector<ManifestJob> parse_manifest(std::istream& in, const std::string& name);

/// parse_manifest of a file; evg::IoError when it cannot be read.
std::vector<ManifestJob> read_manifest(const std::string& path);

/// A stable 64-bit FNV-1a hash of a line, as 16 hex digits.
std::string line_id(const std::string& text);

/// The index of the job on manifest line `line`; evg::InputError naming `--line` when that
/// line holds no job (blank, a comment, or past the end).
std::size_t job_on_line(const std::vector<ManifestJob>& jobs, int line, const std::string& name);

}  // namespace evg::batch
