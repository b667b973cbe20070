#pragma once
// Nothing half-written: a file goes to a temporary name of this run and is renamed into place;
// a whole output folder is built under a staging name and published when complete. Inside an
// open io::OutputTransaction (evg/io/staged_output.hpp) both wait for the transaction's commit.
#include <functional>
#include <string>

namespace evg::io {

/// Runs write(tmp) on a temporary path beside `path` (same extension, unique to this run) and
/// renames it onto `path`, or hands it to the open transaction; removes tmp if write throws.
/// A missing, non-folder or read-only parent is an IoError naming that cause, before writing.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write);

/// Builds `final_dir` under `final_dir.partial-<pid>-<random>`; commit() publishes it (an
/// older `final_dir` is replaced by an atomic exchange), or hands it to the open transaction.
/// Without commit() the staging folder is removed.
class StagingDir {
 public:
  explicit StagingDir(std::string final_dir);
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;
  const std::string& path() const { return staging_; }
  const std::string& final_path() const { return final_; }
  void commit();

 private:
  std::string final_;
  std::string staging_;
  bool committed_ = false;
};

}  // namespace evg::io
