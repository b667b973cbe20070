#include "evg/io/atomic_file.hpp"

#include <unistd.h>

#include <filesystem>

#include "evg/core/error.hpp"

namespace fs = std::filesystem;

namespace evg::io {

std::string temp_path_for(const std::string& path) {
  const fs::path p(path);
  const std::string stem = p.filename().string();
  return (p.parent_path() /
          ("." + stem + ".tmp" + std::to_string(::getpid()) + p.extension().string()))
      .string();
}

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  const std::string tmp = temp_path_for(path);
  try {
    write(tmp);
    fs::rename(tmp, path);
  } catch (const fs::filesystem_error& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw IoError(path, std::string("cannot write: ") + e.what());
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

StagingDir::StagingDir(std::string final_dir) : final_(std::move(final_dir)) {
  while (final_.size() > 1 && final_.back() == '/') final_.pop_back();
  staging_ = final_ + ".partial";
  std::error_code ec;
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw IoError(staging_, "cannot create directory: " + ec.message());
}

StagingDir::~StagingDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagingDir::commit() {
  std::error_code ec;
  const std::string old = final_ + ".old";
  fs::remove_all(old, ec);
  if (fs::exists(final_)) {
    fs::rename(final_, old, ec);
    if (ec) throw IoError(final_, "cannot move the previous output aside: " + ec.message());
  }
  fs::rename(staging_, final_, ec);
  if (ec) throw IoError(final_, "cannot move the finished output into place: " + ec.message());
  fs::remove_all(old, ec);
  committed_ = true;
}

}  // namespace evg::io
