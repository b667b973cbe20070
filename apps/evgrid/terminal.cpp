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
  // A stage's clock starts at its first report, so its rate counts the items after that one
  // (the first report's own items took an unknown time).
  struct Start {
    std::chrono::steady_clock::time_point at;
    std::size_t done = 0;
  };
  struct State {
    std::mutex mutex;
    std::map<std::string, Start> started;
    std::chrono::steady_clock::time_point last_draw{};
  };
  auto state = std::make_shared<State>();
  const bool tty = isatty(STDERR_FILENO);
  return [state, tty](const std::string& stage, std::size_t done, std::size_t total) {
    std::lock_guard<std::mutex> lock(state->mutex);
    const auto now = std::chrono::steady_clock::now();
    const Start& start = state->started.try_emplace(stage, Start{now, done}).first->second;
    const bool finished = done >= total;
    const double since_draw = std::chrono::duration<double>(now - state->last_draw).count();
    if (!finished && since_draw < (tty ? 0.2 : 5.0)) return;
    state->last_draw = now;
    const double elapsed = seconds_since(start.at);
    char rate[64] = "-/s  left -";
    if (elapsed > 0.05 && done > start.done) {
      const double per_second = double(done - start.done) / elapsed;
      std::snprintf(rate, sizeof rate, "%.1f/s  left %.1fs", per_second,
                    double(total - std::min(done, total)) / per_second);
    }
    std::fprintf(stderr, "%s%-12s %zu/%zu  %s  elapsed %.1fs%s", tty ? "\r" : "", stage.c_str(),
                 done, total, rate, elapsed, finished || !tty ? "\n" : "\033[K");
    std::fflush(stderr);
  };
}

}  // namespace evg::app
