#include "evg/io/read_limits.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "evg/core/error.hpp"

namespace evg::io {

std::uint64_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) : 0;
}

std::string describe_bytes(std::uint64_t bytes) {
  char buf[32];
  if (bytes < 1000) {
    std::snprintf(buf, sizeof buf, "%llu B", static_cast<unsigned long long>(bytes));
  } else {
    const char* units[] = {"kB", "MB", "GB", "TB", "PB", "EB"};
    double v = double(bytes) / 1000.0;
    int u = 0;
    while (v >= 1000.0 && u < 5) v /= 1000.0, ++u;
    std::snprintf(buf, sizeof buf, "%.1f %s", v, units[u]);
  }
  return buf;
}

std::uint64_t file_size_of(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw IoError(path, "cannot read: " + ec.message());
  return size;
}

std::uint64_t remaining_bytes(std::istream& in, const std::string& name) {
  const std::istream::pos_type here = in.tellg();
  if (here != std::istream::pos_type(-1)) {
    in.seekg(0, std::ios::end);
    const std::istream::pos_type end = in.tellg();
    in.seekg(here);
    if (in && end != std::istream::pos_type(-1) && end >= here) return std::uint64_t(end - here);
  }
  throw IoError(name, "cannot read: not a file whose size can be known");
}

void check_fits_in_memory(const std::string& path, const std::string& what, std::uint64_t bytes,
                          std::uint64_t limit) {
  if (limit == 0 || bytes <= limit) return;
  throw InputError(path, 0, what,
                   "needs " + describe_bytes(bytes) + " of memory, more than the " +
                       describe_bytes(limit) + " this machine has; refused before allocating");
}

void check_json_file_size(const std::string& path) { check_json_size(path, file_size_of(path)); }

void check_json_size(const std::string& name, std::uint64_t bytes) {
  if (bytes > kMaxJsonFileBytes)
    throw IoError(name, "is " + std::to_string(bytes) + " bytes, over the " +
                            std::to_string(kMaxJsonFileBytes) +
                            " (256 MiB) a JSON file of evgrid may hold");
}

void check_count_fits_file(const std::string& path, const std::string& what, std::uint64_t count,
                           std::uint64_t min_bytes_each, std::uint64_t available) {
  if (min_bytes_each == 0 || count <= available / min_bytes_each) return;
  throw IoError(path, "corrupt or truncated: claims " + std::to_string(count) + " " + what +
                          " of at least " + std::to_string(min_bytes_each) +
                          " bytes each, but only " + describe_bytes(available) + " follow");
}

}  // namespace evg::io
