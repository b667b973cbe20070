// Loading the plain images a grid is coloured from.
#include <tbb/parallel_for.h>

#include <atomic>
#include <mutex>
#include <set>

#include "evg/colour/colour.hpp"
#include "evg/core/colour_gamma.hpp"
#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"

namespace evg::mapper {
namespace {

struct Wanted {
  const io::ViewRecord* view;
  std::size_t camera;
};

std::vector<Wanted> wanted_images(const io::Dataset& dataset, const ColourSourceSelection& sel) {
  const std::set<std::string> ids(sel.view_ids.begin(), sel.view_ids.end());
  std::set<int> stops;  // of the chosen ground views: their training views come along
  for (const io::ViewRecord& v : dataset.views)
    if (ids.count(v.id) && v.kind == io::ViewKind::kGround) stops.insert(v.stop);
  std::set<std::string> found;
  std::vector<Wanted> wanted;
  for (const io::ViewRecord& v : dataset.views) {
    bool take = ids.empty() || ids.count(v.id);
    if (v.kind == io::ViewKind::kOverhead) take = sel.include_overhead;
    if (v.kind == io::ViewKind::kTraining)
      take = sel.include_training && (ids.empty() || stops.count(v.stop) || ids.count(v.id));
    if (ids.count(v.id)) found.insert(v.id);
    if (!take) continue;
    const Rig& rig = dataset.rig_of(v);
    if (v.plain.size() != rig.size())
      throw InputError(dataset.path("dataset.json"), 0, "views." + v.id + ".plain",
                       "has " + std::to_string(v.plain.size()) + " images for " +
                           std::to_string(rig.size()) + " cameras");
    for (std::size_t c = 0; c < v.plain.size(); ++c) wanted.push_back({&v, c});
  }
  for (const std::string& id : ids)
    if (!found.count(id))
      throw InputError(dataset.path("dataset.json"), 0, "views", "no view with id '" + id + "'");
  return wanted;
}

}  // namespace

std::vector<ColourSource> load_colour_sources(const io::Dataset& dataset,
                                              const ColourSourceSelection& selection,
                                              const ProgressFn& progress) {
  const std::vector<Wanted> wanted = wanted_images(dataset, selection);
  std::vector<ColourSource> sources(wanted.size());
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;  // ProgressFn is never called concurrently
  tbb::parallel_for(std::size_t(0), wanted.size(), [&](std::size_t i) {
    const Wanted& w = wanted[i];
    ColourSource& s = sources[i];
    s.view_id = w.view->id;
    s.kind = w.view->kind;
    const Rig& rig = dataset.rig_of(*w.view);
    s.camera = rig.cameras[w.camera].model;
    s.T_world_camera = rig.T_world_camera(w.view->T_world_rig, w.camera);
    s.image = io::read_camera_image(dataset.path(w.view->plain[w.camera]), w.view->id,
                                    rig.cameras[w.camera].name, s.camera.width, s.camera.height);
    // The training camera shares cam0's response (docs/dataset.md), so takes cam0's correction.
    const std::size_t response = w.view->kind == io::ViewKind::kTraining ? 0 : w.camera;
    if (!dataset.colour_gamma.empty()) correct_colour(s.image, dataset.colour_gamma.at(response));
    const std::size_t n = ++done;
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress("load images", n, wanted.size());
  });
  return sources;
}

}  // namespace evg::mapper
