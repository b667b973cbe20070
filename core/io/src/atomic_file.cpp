#include "evg/io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "evg/core/error.hpp"
#include "evg/io/staged_output.hpp"

namespace fs = std::filesystem;

namespace evg::io {
namespace {

/// The real reason a file cannot be created in `path`'s folder (missing, not a folder,
/// read-only), instead of a stream's bare failure later.
void check_folder_writable(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  const std::string folder = parent.empty() ? "." : parent.string();
  std::error_code ec;
  const fs::file_status st = fs::status(folder, ec);
  if (!fs::exists(st))
    throw IoError(path, "cannot write: the folder '" + folder + "' does not exist");
  if (!fs::is_directory(st)) throw IoError(path, "cannot write: '" + folder + "' is not a folder");
  if (::access(folder.c_str(), W_OK) != 0)
    throw IoError(path, "cannot write in the folder '" + folder + "': " + std::strerror(errno));
}

}  // namespace

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  check_folder_writable(path);
  const bool in_staging_folder = staged_detail::inside_zone(path);
  if (!in_staging_folder) clean_stale_staging(path);
  const std::string tmp = staging_name(path, true);
  try {
    write(tmp);
    OutputTransaction* tx = OutputTransaction::current();
    if (tx && !in_staging_folder && !ImmediateWrites::active()) {
      tx->adopt(tmp, path);
    } else if (::rename(tmp.c_str(), path.c_str()) != 0) {
      throw IoError(
          path, std::string("cannot move the finished file into place: ") + std::strerror(errno));
    }
  } catch (const fs::filesystem_error& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw IoError(path, std::string("cannot write: ") + e.code().message());
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

StagingDir::StagingDir(std::string final_dir) : final_(std::move(final_dir)) {
  while (final_.size() > 1 && final_.back() == '/') final_.pop_back();
  const fs::path parent = fs::path(final_).parent_path();
  if (!parent.empty()) {
    try {
      make_output_directories(parent.string());
    } catch (const IoError& e) {
      throw IoError(final_, std::string("cannot make its folder: ") + e.what());
    }
  }
  if (!staged_detail::inside_zone(final_)) clean_stale_staging(final_);
  staging_ = staging_name(final_, false);
  std::error_code ec;
  if (!fs::create_directory(staging_, ec) || ec)
    throw IoError(final_, "cannot create its staging folder " + staging_ + ": " +
                              (ec ? ec.message() : std::string("it exists")));
  staged_detail::add_zone(staging_);
}

StagingDir::~StagingDir() {
  if (committed_) return;
  staged_detail::remove_zone(staging_);
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagingDir::commit() {
  staged_detail::remove_zone(staging_);
  OutputTransaction* tx = OutputTransaction::current();
  if (tx && !staged_detail::inside_zone(final_) && !ImmediateWrites::active()) {
    tx->adopt(staging_, final_);
    committed_ = true;
    return;
  }
  std::string aside;
  try {
    const Publish how = publish(staging_, final_, &aside);
    std::error_code ec;
    if (how == Publish::kExchanged) fs::remove_all(staging_, ec);  // now the old version
    if (how == Publish::kMovedAside) fs::remove_all(aside, ec);
  } catch (...) {
    staged_detail::add_zone(staging_);  // the destructor removes it again
    throw;
  }
  committed_ = true;
}

}  // namespace evg::io
