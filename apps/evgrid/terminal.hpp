#pragma once
// Terminal output shared by the subcommands: progress lines and run summaries.
#include <chrono>
#include <string>

#include "evg/core/progress.hpp"

namespace evg::app {

/// A ProgressFn that draws "stage  done/total  rate/s  ETA" on stderr, at most 5 times a second.
ProgressFn progress_printer();

/// Peak resident memory of this process so far [MiB].
double peak_memory_mib();

/// Seconds since `start`.
double seconds_since(std::chrono::steady_clock::time_point start);

}  // namespace evg::app
