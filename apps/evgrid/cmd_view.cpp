// evgrid view: a run folder (grid, colours, truth verdicts, the rig's stops and images) in
// the browser. Serves the page on 127.0.0.1 only, or writes it as static files (--export).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/io/staged_output.hpp"
#include "evg/viewer/viewer.hpp"
#include "output_guard.hpp"
#include "static_server.hpp"
#include "threshold_options.hpp"

namespace fs = std::filesystem;

namespace evg::app {
namespace {

struct ViewArgs {
  std::string run, export_dir, web_dir = EVG_VIEWER_WEB_DIR;
  int port = 8765;
  viewer::ExportOptions options;
};

void print_summary(const viewer::ExportSummary& s) {
  std::printf("%zu occupied cells (%zu drawn with the truth's misses), %zu stops, %zu images\n",
              s.occupied, s.cells, s.stops, s.images.size());
  for (const auto& note : s.notes) std::printf("note: %s\n", note.c_str());
}

/// A scratch folder for the page while it is served, removed when the server stops.
struct ScratchDir {
  std::string path;
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "evgrid-view-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw IoError(pattern, "cannot create a scratch folder");
    path = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

void run_view(ViewArgs a) {
  if (a.port < 0 || a.port > 65535) throw InputError("", 0, "--port", "must be 0..65535");
  const viewer::RunFiles run = viewer::find_run_files(a.run);
  a.options.web_dir = a.web_dir;
  if (!a.export_dir.empty()) {
    refuse_outputs_over_inputs({{"--export", a.export_dir}}, {{"RUN dataset", run.dataset_dir},
                                                              {"RUN grid", run.grid_path},
                                                              {"RUN colours", run.colours_path},
                                                              {"RUN scores", run.scores_path}});
    const auto summary = viewer::export_viewer(run, a.export_dir, a.options);
    std::printf("wrote %s/index.html: ", a.export_dir.c_str());
    print_summary(summary);
    std::printf("open it through any static web server, e.g. python3 -m http.server -d %s\n",
                a.export_dir.c_str());
    return;
  }
  // The served page is scratch, not an output: it must be on disk before the server starts,
  // not when the command ends.
  const io::ImmediateWrites page_now;
  ScratchDir scratch;
  const std::string page = scratch.path + "/page";
  a.options.copy_images = false;  // served from the data set instead
  const auto summary = viewer::export_viewer(run, page, a.options);
  print_summary(summary);
  serve_until_interrupted({page, run.dataset_dir, summary.images}, a.port, [](int port) {
    std::printf("evgrid view: http://127.0.0.1:%d/ (Ctrl-C stops)\n", port);
    std::fflush(stdout);
  });
}

const RegisterCommand kView{
    {"view", "Look at a run in the browser: grid, truth verdicts, stops and images",
     [](CLI::App& sub) {
       auto a = std::make_shared<ViewArgs>();
       sub.add_option("run", a->run, "run folder (map.evg, dataset/, scores.json: what exists)")
           ->required();
       sub.add_option("--port", a->port, "port on 127.0.0.1 (0: any free one)")->default_val(8765);
       sub.add_option("--export", a->export_dir,
                      "write the page and its data here instead of serving them");
       sub.add_option("--web", a->web_dir, "the bundled page (default: the build's)");
       add_threshold_options(sub, a->options.thresholds);
       sub.callback([a] { run_view(*a); });
     }}};

}  // namespace
}  // namespace evg::app
