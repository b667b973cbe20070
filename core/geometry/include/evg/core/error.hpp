#pragma once
// Typed errors. Library code throws these; only apps/ prints them.
#include <stdexcept>
#include <string>

namespace evg {

/// Base of every evgrid error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad user input: a scene, config or argument. Names the file, line and key where known.
class InputError : public Error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// A file that cannot be read or written, or whose contents are corrupt or truncated.
class IoError : public Error {
 public:
  IoError(std::string path, const std::string& message);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Two inputs that must agree (grid shapes, image sizes) do not.
class ShapeError : public Error {
 public:
  using Error::Error;
};

}  // namespace evg
