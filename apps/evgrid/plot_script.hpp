#pragma once
// Pictures are drawn by Python scripts (matplotlib) over the JSON a command writes.
#include <string>

namespace evg::app {

/// Runs `script JSON PNG` with Debian's python3 and writes PNG atomically (inside the
/// command's output transaction, the staged JSON is read). A missing script or a failed
/// run (no matplotlib) prints why and leaves no PNG; nothing is thrown for either.
void plot_with_script(const std::string& script, const std::string& json, const std::string& png);

}  // namespace evg::app
