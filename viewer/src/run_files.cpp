#include <filesystem>

#include "evg/core/error.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/viewer/viewer.hpp"

namespace fs = std::filesystem;

namespace evg::viewer {
namespace {

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

/// RUN/map.evg (what scripts/demo writes), else the one float grid in RUN; a folder holding
/// several other grids names none, so the page never guesses between them.
std::string find_grid(const fs::path& run) {
  if (is_file(run / "map.evg")) return (run / "map.evg").string();
  std::vector<std::string> grids;
  for (const auto& entry : fs::directory_iterator(run)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".evg") continue;
    try {
      if (io::read_grid_info(entry.path().string()).dtype == io::GridDType::kFloat32)
        grids.push_back(entry.path().string());
    } catch (const IoError&) {
      // Not a grid of ours: the run's other files are not the viewer's business.
    }
  }
  return grids.size() == 1 ? grids.front() : std::string();
}

}  // namespace

RunFiles find_run_files(const std::string& run_dir) {
  const fs::path run(run_dir);
  std::error_code ec;
  if (!fs::is_directory(run, ec)) throw InputError("", 0, "RUN", run_dir + " is no folder");
  RunFiles f;
  f.run_dir = run_dir;
  if (is_file(run / "dataset" / "dataset.json"))
    f.dataset_dir = (run / "dataset").string();
  else if (is_file(run / "dataset.json"))
    f.dataset_dir = run.string();
  f.grid_path = find_grid(run);
  if (f.grid_path.empty() && f.dataset_dir.empty())
    throw InputError("", 0, "RUN",
                     run_dir + " holds neither a grid (map.evg) nor a data set (dataset.json)");
  if (!f.grid_path.empty() && is_file(io::colour_companion_path(f.grid_path)))
    f.colours_path = io::colour_companion_path(f.grid_path);
  if (!f.dataset_dir.empty() && is_file(fs::path(f.dataset_dir) / "truth" / "truth.json")) {
    const io::DatasetTruth truth = io::read_truth(f.dataset_dir);
    const fs::path occupancy = fs::path(f.dataset_dir) / truth.occupancy;
    if (!truth.occupancy.empty() && is_file(occupancy)) f.truth_path = occupancy.string();
  }
  if (is_file(run / "scores.json")) f.scores_path = (run / "scores.json").string();
  return f;
}

}  // namespace evg::viewer
