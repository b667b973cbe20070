#pragma once
// Subcommands register themselves: each cmd_*.cpp defines one static RegisterCommand.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace evg::app {

struct Command {
  std::string name;
  std::string help;
  /// Adds options to `sub` and sets its callback (which may throw evg::Error or ExitStatus).
  std::function<void(CLI::App& sub)> setup;
};

std::vector<Command>& commands();

struct RegisterCommand {
  explicit RegisterCommand(Command c) { commands().push_back(std::move(c)); }
};

/// Thrown by a command that wants a specific exit status (e.g. 3 for a regression).
struct ExitStatus {
  int code;
};

}  // namespace evg::app
