#include "static_server.hpp"

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "evg/core/error.hpp"

namespace evg::app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void request_stop(int) { g_stop = true; }

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void serve_until_interrupted(const StaticSite& site, int port,
                             const std::function<void(int)>& on_listening) {
  httplib::Server server;
  if (!server.set_mount_point("/", site.root)) throw IoError(site.root, "cannot serve this folder");
  // httplib compresses every compressible response anew, brotli at quality 11 when the browser
  // accepts it: 1.5 s for the 580 kB page script on every load. Over 127.0.0.1 compression buys
  // nothing, so the script goes out as a JavaScript type outside httplib's compressible list.
  server.set_file_extension_and_mimetype_mapping("js", "application/x-javascript");
  // Headers and body are separate writes: without this a kept-alive connection's next response
  // waits out the delayed ACK (40 ms).
  server.set_tcp_nodelay(true);
  // Only the listed files, looked up by exact name: no path from a request reaches the disk.
  const std::set<std::string> extras(site.extras.begin(), site.extras.end());
  server.Get(R"(/dataset/(.+))", [&](const httplib::Request& req, httplib::Response& res) {
    const auto it = extras.find(req.matches[1].str());
    if (it == extras.end()) {
      res.status = 404;
      return;
    }
    const std::filesystem::path file = std::filesystem::path(site.extra_dir) / *it;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
      res.status = 404;
      return;
    }
    res.set_content(read_file(file), "image/png");
  });
  const int bound = port == 0 ? server.bind_to_any_port("127.0.0.1")
                              : (server.bind_to_port("127.0.0.1", port) ? port : -1);
  if (bound < 0)
    throw InputError("", 0, "--port", std::to_string(port) + " cannot be bound on 127.0.0.1");
  g_stop = false;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  // httplib's stop() is not safe in a signal handler: a watcher thread calls it instead.
  std::thread watcher([&] {
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server.stop();
  });
  on_listening(bound);
  server.listen_after_bind();
  g_stop = true;
  watcher.join();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace evg::app
