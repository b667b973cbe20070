// evgrid: one command line over the evgrid libraries. Only this layer prints.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <new>

#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/io/staged_output.hpp"
#include "terminal.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "evgrid: 3D occupancy-evidence grids from trinocular stereo, with a synthetic truth"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "evgrid 0.1.0");
  for (auto& c : evg::app::commands()) c.setup(*app.add_subcommand(c.name, c.help));
  // CLI11 would only say "a subcommand is required": name the word that is none.
  const auto& known = evg::app::commands();
  if (argc > 1 && argv[1][0] != '-' &&
      std::none_of(known.begin(), known.end(),
                   [&](const evg::app::Command& c) { return c.name == argv[1]; })) {
    std::fprintf(stderr, "evgrid: error: '%s' is no subcommand (evgrid --help lists them)\n",
                 argv[1]);
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  // Every output of the command is staged and published together after it returns; an error
  // (or a kill) before that leaves the old outputs untouched and nothing new.
  evg::io::OutputTransaction outputs;
  // Said after an error when the command had already staged outputs (it may have printed
  // "wrote ..." for them): none of them was published.
  const auto nothing_written = [&] {
    if (outputs.staged_count() > 0)
      std::fprintf(stderr, "evgrid: no output was written (a command writes all or none)\n");
  };
  try {
    try {
      app.parse(argc, argv);
    } catch (const evg::app::ExitStatus&) {
      outputs.commit();  // finished, with a verdict (score's regression, batch's failed jobs)
      throw;
    }
    outputs.commit();
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // Every user error exits 2 (README), command-line mistakes too.
    std::fprintf(stderr, "evgrid: error: %s\nRun with --help for more information.\n", e.what());
    return 2;
  } catch (const evg::app::ExitStatus& s) {
    return s.code;
  } catch (const evg::Error& e) {
    std::fprintf(stderr, "evgrid: error: %s\n", e.what());
    nothing_written();
    return 2;
  } catch (const std::bad_alloc&) {
    // Work too large for this machine is the user's to change, like bad input (README).
    std::fprintf(stderr,
                 "evgrid: error: out of memory: the work needs more memory than this machine "
                 "has (a smaller grid, fewer views or --quick needs less); nothing was written\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evgrid: internal error: %s\n", e.what());
    nothing_written();
    return 70;
  }
  std::fprintf(stderr, "evgrid %s: %.2f s, peak memory %.0f MiB\n",
               app.get_subcommands().front()->get_name().c_str(), evg::app::seconds_since(start),
               evg::app::peak_memory_mib());
  return 0;
}
