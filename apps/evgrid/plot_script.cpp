#include "plot_script.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "evg/io/atomic_file.hpp"
#include "evg/io/staged_output.hpp"

namespace evg::app {
namespace {
struct PlotFailed {};
}  // namespace

void plot_with_script(const std::string& script, const std::string& json, const std::string& png) {
  if (!std::filesystem::exists(script)) {
    std::printf("no plot: %s not found\n", script.c_str());
    return;
  }
  // Debian's python3 (where python3-matplotlib installs) before whatever python3 is first.
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  // The JSON is still staged (the command's outputs are published together at the end).
  const io::OutputTransaction* outputs = io::OutputTransaction::current();
  const std::string staged_json = outputs ? outputs->readable_path(json) : json;
  try {
    io::write_atomically(png, [&](const std::string& tmp) {
      const std::string cmd = python + " '" + script + "' '" + staged_json + "' '" + tmp + "'";
      if (std::system(cmd.c_str()) != 0) throw PlotFailed{};
    });
    std::printf("wrote %s\n", png.c_str());
  } catch (const PlotFailed&) {
    std::printf("no plot: %s failed (python3 with matplotlib needed)\n", script.c_str());
  }
}

}  // namespace evg::app
