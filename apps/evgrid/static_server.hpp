#pragma once
// A static web server on 127.0.0.1 for `evgrid view`: the files under one folder, plus a fixed
// list of files of another (the data set's view images). Kept apart from the commands because
// cpp-httplib's system headers (resolv.h's `_res`) clash with Eigen's.
#include <functional>
#include <string>
#include <vector>

namespace evg::app {

struct StaticSite {
  std::string root;                 ///< served at / (requests with ".." are refused)
  std::string extra_dir;            ///< served at /dataset/, only the files below
  std::vector<std::string> extras;  ///< paths relative to extra_dir
};

/// Binds 127.0.0.1:port (0: any free port), calls on_listening(port) and serves until SIGINT
/// or SIGTERM. Throws evg::InputError (key --port) when the port cannot be bound.
void serve_until_interrupted(const StaticSite& site, int port,
                             const std::function<void(int)>& on_listening);

}  // namespace evg::app
