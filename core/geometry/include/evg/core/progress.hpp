#pragma once
// Long library work reports progress through this callback; apps/ decides how to show it.
#include <cstddef>
#include <functional>
#include <string>

namespace evg {

/// done out of total units of `stage`. May be called from worker threads, never concurrently.
using ProgressFn =
    std::function<void(const std::string& stage, std::size_t done, std::size_t total)>;

}  // namespace evg
