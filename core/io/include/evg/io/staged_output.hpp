#pragma once
// Transactional outputs: every file and folder a command writes is staged under a name of its
// own run (NAME.partial-<pid>-<random>) and the whole set is published together at the end, so
// a command leaves either each output whole and new or the old ones untouched (docs/dataset.md,
// "Outputs"). An existing output is replaced by an atomic exchange (renameat2), so there is no
// moment at which a kill leaves no whole copy; staging left by a killed run is recognised by its
// dead pid and removed (or, for a folder moved aside, restored) by the next run that writes
// the same output.
#include <filesystem>
#include <string>
#include <vector>

namespace evg::io {

/// A name beside `final_path` unique to this run: `NAME.partial-<pid>-<random>` for folders,
/// `.NAME.partial-<pid>-<random>.EXT` for files (writers choose a format by the extension).
std::string staging_name(const std::string& final_path, bool hidden_file);

/// Removes the staging that runs which are no longer alive left beside `final_path` (a folder
/// they had moved aside is moved back when `final_path` is missing). Returns how many entries
/// it removed or restored; staging of live runs, this one included, is never touched.
std::size_t clean_stale_staging(const std::string& final_path);

/// Publishes `staged` as `final_path` in one atomic step: a plain rename when `final_path` does
/// not exist, an exchange when it does (the old version is then at `staged`). Where the file
/// system cannot exchange, the old version is first renamed aside (returned in `aside`).
enum class Publish { kNew, kExchanged, kMovedAside };
Publish publish(const std::string& staged, const std::string& final_path, std::string* aside);

/// The outputs of one command. While a transaction is open (at most one is current; a newer
/// one shadows an older until it ends), write_atomically() and StagingDir::commit() hand their
/// finished temporary file or folder to it instead of renaming it into place; commit()
/// publishes them all, the destructor without commit() removes them and any folder it made.
class OutputTransaction {
 public:
  OutputTransaction();
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;

  /// The transaction now open, or nullptr.
  static OutputTransaction* current();

  /// Takes `staged` (a finished file or folder) to be published as `final_path` on commit().
  /// A second adoption of the same final path replaces the first.
  void adopt(const std::string& staged, const std::string& final_path);
  /// Creates `dir` and its missing parents; those it created are removed again on rollback.
  void make_directories(const std::string& dir);
  /// Where the content of `final_path` is now: its staged copy when adopted, else itself.
  std::string readable_path(const std::string& final_path) const;
  std::size_t staged_count() const { return entries_.size(); }

  /// Publishes every adopted output in adoption order, then removes the old versions. If a
  /// step fails, those already published are put back and IoError names the failed output.
  void commit();

 private:
  struct Entry {
    std::string staged, final_path;
  };
  void discard() noexcept;
  std::vector<Entry> entries_;
  std::vector<std::string> made_dirs_;
  OutputTransaction* shadowed_ = nullptr;
  bool done_ = false;
};

/// Creates `dir` (and parents) as an output folder: inside an open transaction the folders it
/// creates are removed again if the command fails.
void make_output_directories(const std::string& dir);

/// While alive, write_atomically() renames straight into place even inside a transaction:
/// for state a run must keep when it is killed or fails (learn's checkpoint and ranges cache,
/// batch's job markers).
class ImmediateWrites {
 public:
  ImmediateWrites();
  ~ImmediateWrites();
  ImmediateWrites(const ImmediateWrites&) = delete;
  ImmediateWrites& operator=(const ImmediateWrites&) = delete;
  static bool active();
};

namespace staged_detail {
/// Staging folders being built now: writes inside them are immediate (the folder is one output).
void add_zone(const std::string& dir);
void remove_zone(const std::string& dir);
bool inside_zone(const std::string& path);
}  // namespace staged_detail

}  // namespace evg::io
