#include "terminal.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <memory>
#include <mutex>

namespace evg::app {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double peak_memory_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux reports KiB
}

ProgressFn progress_printer() {
  struct State {
    std::mutex mutex;
    std::map<std::string, std::chrono::steady_clock::time_point> started;
    std::chrono::steady_clock::time_point last_draw{};
  };
  auto state = std::make_shared<State>();
  const bool tty = isatty(STDERR_FILENO);
  return [state, tty](const std::string& stage, std::size_t done, std::size_t total) {
    std::lock_guard<std::mutex> lock(state->mutex);
    const auto now = std::chrono::steady_clock::now();
    auto it = state->started.try_emplace(stage, now).first;
    const bool finished = done >= total;
    const double since_draw = std::chrono::duration<double>(now - state->last_draw).count();
    if (!finished && since_draw < (tty ? 0.2 : 5.0)) return;
    state->last_draw = now;
    const double elapsed = seconds_since(it->second);
    const double rate = elapsed > 0 ? done / elapsed : 0.0;
    const double eta = rate > 0 ? (total - done) / rate : 0.0;
    std::fprintf(stderr, "%s%-12s %zu/%zu  %.1f/s  elapsed %.1fs  left %.1fs%s", tty ? "\r" : "",
                 stage.c_str(), done, total, rate, elapsed, eta,
                 finished || !tty ? "\n" : "\033[K");
    std::fflush(stderr);
  };
}

}  // namespace evg::app
