#include "evg/core/error.hpp"

namespace evg {
namespace {
std::string located(const std::string& file, int line, const std::string& key,
                    const std::string& message) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line);
  if (!key.empty()) where += (where.empty() ? "" : ": ") + std::string("'") + key + "'";
  return where.empty() ? message : where + ": " + message;
}
}  // namespace

InputError::InputError(std::string file, int line, std::string key, const std::string& message)
    : Error(located(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

IoError::IoError(std::string path, const std::string& message)
    : Error(path + ": " + message), path_(std::move(path)) {}

}  // namespace evg
