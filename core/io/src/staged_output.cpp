#include "evg/io/staged_output.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <random>
#include <string>

#include "evg/core/error.hpp"

namespace fs = std::filesystem;

namespace evg::io {
namespace {

std::mutex g_mutex;  // guards g_current and g_zones (simulate writes from many threads)
OutputTransaction* g_current = nullptr;
std::vector<std::string> g_zones;
std::atomic<int> g_immediate{0};

std::string clean(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  return p;
}

std::string absolute_normal(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) p = path;
  return p.lexically_normal().string();
}

std::string run_tag() {
  static const std::uint32_t salt = std::random_device{}();
  static std::atomic<std::uint32_t> counter{0};
  char buf[40];
  std::snprintf(buf, sizeof buf, "%ld-%08x", static_cast<long>(::getpid()),
                salt ^ (counter.fetch_add(1) * 2654435761u));
  return buf;
}

/// A killed run whose parent died too stays a zombie until something reaps it, and kill(pid, 0)
/// answers for zombies: /proc says whether the process is one (state Z or X).
bool zombie(long pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return false;
  const auto paren = text.rfind(')');  // the command name may hold spaces and parentheses
  return paren != std::string::npos && paren + 2 < text.size() &&
         (text[paren + 2] == 'Z' || text[paren + 2] == 'X');
}

bool process_alive(long pid) {
  if (pid < 0) return true;  // unparsable: never ours to remove
  if (pid == static_cast<long>(::getpid())) return true;
  return (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM) && !zombie(pid);
}

/// The pid in `name` after `prefix` when `name` is `prefix<pid>-<hex>[...]`, else -1.
long staged_pid(const std::string& name, const std::string& prefix) {
  if (name.compare(0, prefix.size(), prefix) != 0) return -1;
  std::size_t i = prefix.size(), digits = 0;
  long pid = 0;
  while (i < name.size() && name[i] >= '0' && name[i] <= '9' && digits < 10) {
    pid = pid * 10 + (name[i] - '0');
    ++i, ++digits;
  }
  if (digits == 0 || i >= name.size() || name[i] != '-') return -1;
  return pid;
}

/// The pid of an earlier version's temporary file `.NAME.tmp<pid>[.EXT]`, else -1.
long legacy_temp_pid(const std::string& entry, const std::string& name) {
  const std::string prefix = "." + name + ".tmp";
  if (entry.compare(0, prefix.size(), prefix) != 0) return -1;
  std::size_t i = prefix.size();
  long pid = 0;
  while (i < entry.size() && entry[i] >= '0' && entry[i] <= '9' && i - prefix.size() < 10)
    pid = pid * 10 + (entry[i++] - '0');
  if (i == prefix.size() || (i < entry.size() && entry[i] != '.')) return -1;
  return pid;
}

int rename2(const std::string& from, const std::string& to, unsigned flags) {
  return ::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), flags);
}

bool cannot_exchange(int err) { return err == EINVAL || err == ENOSYS || err == ENOTSUP; }

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw IoError(path, what + ": " + std::strerror(err));
}

}  // namespace

std::string staging_name(const std::string& final_path, bool hidden_file) {
  const fs::path p(clean(final_path));
  const std::string name = p.filename().string();
  if (!hidden_file) return p.string() + ".partial-" + run_tag();
  return (p.parent_path() / ("." + name + ".partial-" + run_tag() + p.extension().string()))
      .string();
}

std::size_t clean_stale_staging(const std::string& final_path) {
  const fs::path p(clean(final_path));
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string name = p.filename().string();
  const std::string folder = name + ".partial-", file = "." + name + ".partial-",
                    aside = name + ".old-";
  std::size_t cleaned = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string entry = e.path().filename().string();
    long pid = staged_pid(entry, folder);
    if (pid < 0) pid = staged_pid(entry, file);
    if (pid < 0) pid = legacy_temp_pid(entry, name);
    long aside_pid = pid < 0 ? staged_pid(entry, aside) : -1;
    // Earlier versions staged under NAME.partial and moved aside to NAME.old, without a pid.
    if (entry == name + ".partial") pid = 0;
    if (entry == name + ".old") aside_pid = 0;
    if (pid < 0 && aside_pid < 0) continue;
    const long owner = pid < 0 ? aside_pid : pid;
    if (owner != 0 && process_alive(owner)) continue;
    std::error_code ignored;
    if (aside_pid >= 0 && !fs::exists(fs::symlink_status(p, ignored))) {
      // A run killed between moving the old folder aside and moving the new one in (only
      // where exchange is not supported): the aside copy is the only whole one.
      if (::rename(e.path().c_str(), p.c_str()) == 0) ++cleaned;
      continue;
    }
    if (fs::remove_all(e.path(), ignored) > 0) ++cleaned;
  }
  return cleaned;
}

Publish publish(const std::string& staged, const std::string& final_path, std::string* aside) {
  for (int attempt = 0; attempt < 16; ++attempt) {
    if (rename2(staged, final_path, RENAME_NOREPLACE) == 0) return Publish::kNew;
    int err = errno;
    if (err == EEXIST || err == ENOTEMPTY) {
      if (rename2(staged, final_path, RENAME_EXCHANGE) == 0) return Publish::kExchanged;
      err = errno;
      if (err == ENOENT) continue;  // another run just moved it: try again
    }
    if (!cannot_exchange(err)) fail(final_path, "cannot move the finished output into place", err);
    // No renameat2 here: a file is replaced atomically by rename(); a folder is moved aside
    // first under a name clean_stale_staging() restores if a kill comes in between.
    std::error_code ec;
    if (fs::is_directory(final_path, ec)) {
      const std::string old = clean(final_path) + ".old-" + run_tag();
      if (::rename(final_path.c_str(), old.c_str()) != 0) {
        if (errno == ENOENT) continue;
        fail(final_path, "cannot move the previous output aside", errno);
      }
      if (::rename(staged.c_str(), final_path.c_str()) != 0) {
        const int e = errno;
        ::rename(old.c_str(), final_path.c_str());
        fail(final_path, "cannot move the finished output into place", e);
      }
      if (aside) *aside = old;
      return Publish::kMovedAside;
    }
    if (::rename(staged.c_str(), final_path.c_str()) != 0)
      fail(final_path, "cannot move the finished output into place", errno);
    return Publish::kNew;
  }
  throw IoError(final_path,
                "cannot move the finished output into place: other runs keep "
                "replacing it");
}

OutputTransaction::OutputTransaction() {
  std::lock_guard<std::mutex> lock(g_mutex);
  shadowed_ = g_current;
  g_current = this;
}

OutputTransaction::~OutputTransaction() {
  if (!done_) discard();
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_current == this) g_current = shadowed_;
}

OutputTransaction* OutputTransaction::current() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_current;
}

void OutputTransaction::adopt(const std::string& staged, const std::string& final_path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  const std::string key = absolute_normal(clean(final_path));
  for (Entry& e : entries_)
    if (absolute_normal(e.final_path) == key) {
      std::error_code ec;
      fs::remove_all(e.staged, ec);
      e.staged = staged;
      return;
    }
  entries_.push_back({staged, clean(final_path)});
}

void OutputTransaction::make_directories(const std::string& dir) {
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = fs::path(clean(dir)); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, ec) && ec)
      fail(it->string(), "cannot create the folder", ec.value());
    std::lock_guard<std::mutex> lock(g_mutex);
    made_dirs_.push_back(it->string());
  }
}

std::string OutputTransaction::readable_path(const std::string& final_path) const {
  std::lock_guard<std::mutex> lock(g_mutex);
  const std::string key = absolute_normal(clean(final_path));
  for (const Entry& e : entries_)
    if (absolute_normal(e.final_path) == key) return e.staged;
  return final_path;
}

void OutputTransaction::commit() {
  struct Done {
    const Entry* entry;
    Publish how;
    std::string aside;
  };
  std::vector<Done> done;
  try {
    for (const Entry& e : entries_) {
      Done d{&e, Publish::kNew, {}};
      d.how = publish(e.staged, e.final_path, &d.aside);
      done.push_back(d);
    }
  } catch (...) {
    for (auto it = done.rbegin(); it != done.rend(); ++it) {  // put the old versions back
      std::error_code ec;
      if (it->how == Publish::kExchanged)
        rename2(it->entry->staged, it->entry->final_path, RENAME_EXCHANGE);
      else if (it->how == Publish::kNew)
        fs::remove_all(it->entry->final_path, ec);
      else {
        fs::remove_all(it->entry->final_path, ec);
        ::rename(it->aside.c_str(), it->entry->final_path.c_str());
      }
    }
    discard();
    throw;
  }
  for (const Done& d : done) {  // the old versions, now beside the new ones
    std::error_code ec;
    if (d.how == Publish::kExchanged) fs::remove_all(d.entry->staged, ec);
    if (d.how == Publish::kMovedAside) fs::remove_all(d.aside, ec);
  }
  done_ = true;
}

void OutputTransaction::discard() noexcept {
  std::error_code ec;
  for (const Entry& e : entries_) fs::remove_all(e.staged, ec);
  for (auto it = made_dirs_.rbegin(); it != made_dirs_.rend(); ++it)
    fs::remove(*it, ec);  // only when still empty: never what another run put there
  entries_.clear();
  made_dirs_.clear();
  done_ = true;
}

void make_output_directories(const std::string& dir) {
  if (OutputTransaction* tx = OutputTransaction::current()) return tx->make_directories(dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) fail(dir, "cannot create the folder", ec.value());
}

ImmediateWrites::ImmediateWrites() { ++g_immediate; }
ImmediateWrites::~ImmediateWrites() { --g_immediate; }
bool ImmediateWrites::active() { return g_immediate.load() > 0; }

namespace staged_detail {

void add_zone(const std::string& dir) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_zones.push_back(absolute_normal(dir) + "/");
}

void remove_zone(const std::string& dir) {
  std::lock_guard<std::mutex> lock(g_mutex);
  const std::string z = absolute_normal(dir) + "/";
  for (auto it = g_zones.begin(); it != g_zones.end(); ++it)
    if (*it == z) {
      g_zones.erase(it);
      return;
    }
}

bool inside_zone(const std::string& path) {
  const std::string p = absolute_normal(path);
  std::lock_guard<std::mutex> lock(g_mutex);
  for (const std::string& z : g_zones)
    if (p.compare(0, z.size(), z) == 0) return true;
  return false;
}

}  // namespace staged_detail
}  // namespace evg::io
