#pragma once
// Nothing half-written: files go to a temporary name and are renamed into place; a whole
// output directory is built under a staging name and renamed when complete.
#include <functional>
#include <string>

namespace evg::io {

/// A temporary path beside `path` that keeps its extension (image writers choose by it).
std::string temp_path_for(const std::string& path);

/// Runs write(tmp) and renames tmp onto path; removes tmp if write throws.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write);

/// Builds `final_dir` under `final_dir + ".partial"`; commit() swaps it into place (replacing
/// an older `final_dir`). Without commit() the staging directory is removed.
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
