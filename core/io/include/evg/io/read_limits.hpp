#pragma once
// Readers validate before they allocate: every count a file states is checked against the
// bytes the file holds and against this machine's memory before a vector of that size exists,
// so a corrupt or hostile 80-byte header is refused at once instead of after gigabytes.
#include <cstdint>
#include <istream>
#include <string>

namespace evg::io {

/// Physical memory of this machine in bytes (sysconf), 0 where unknown.
std::uint64_t physical_memory_bytes();

/// A size for messages: "812 B", "3.4 MB", "8.6 GB".
std::string describe_bytes(std::uint64_t bytes);

/// The size of the file at `path`; IoError naming the cause when it cannot be read.
std::uint64_t file_size_of(const std::string& path);

/// The bytes from the stream's position to its end, the position kept: what a reader checks a
/// header's counts against, for a file and an in-memory stream alike. IoError naming `name`
/// when the stream cannot seek (a pipe).
std::uint64_t remaining_bytes(std::istream& in, const std::string& name);

/// Throws InputError naming `path`, `what` and both sizes when `bytes` exceed `limit` (by
/// default this machine's physical memory): a request that would not fit is refused before
/// it is made.
void check_fits_in_memory(const std::string& path, const std::string& what, std::uint64_t bytes,
                          std::uint64_t limit = physical_memory_bytes());

/// JSON files (data sets, calibrations, sensor models, checkpoints) are parsed whole; one larger
/// than this is refused before parsing (the default hallway's dataset.json is about 0.2 MB).
constexpr std::uint64_t kMaxJsonFileBytes = std::uint64_t(256) << 20;

/// IoError when the JSON file at `path` is missing, unreadable or over kMaxJsonFileBytes.
void check_json_file_size(const std::string& path);
/// IoError naming `name` when a JSON text of `bytes` bytes is over kMaxJsonFileBytes.
void check_json_size(const std::string& name, std::uint64_t bytes);

/// Throws IoError when a header's `count` items of at least `min_bytes_each` bytes would need
/// more than the `available` bytes the file still holds ("claims N views ... holds M bytes").
void check_count_fits_file(const std::string& path, const std::string& what, std::uint64_t count,
                           std::uint64_t min_bytes_each, std::uint64_t available);

}  // namespace evg::io
