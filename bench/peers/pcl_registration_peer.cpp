// PCL's ICP, GICP and NDT on the pairs of an `evgrid stress-registration --keep-maps` run
// (docs/registration.md, "Peers"): per stop, the same partial samples (select_samples, the
// cells evgrid scores) as the source, the working map's occupied cell centres as the target,
// every trial's own first guess, and the same verdict: the worst-case displacement of the
// partial's occupied cells within 5 m of the rig, against the truth (the identity).
//
//   pcl_registration_peer STRESS_DIR [--methods icp,gicp,ndt] [--max-distance M]
//                         [--ndt-resolution M] [--out PEERS.json]
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "evg/core/error.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/register/register.hpp"

namespace {

using evg::Pose;
using evg::Vec3;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

constexpr double kSuccessMetres = 0.005;
constexpr double kRadiusMetres = 5.0;

struct Options {
  std::string dir, out;
  std::vector<std::string> methods{"icp", "gicp", "ndt"};
  double max_distance = 0.3;    // correspondence distance of ICP and GICP [m]
  double ndt_resolution = 0.2;  // NDT voxel edge [m]
  int max_iterations = 50;
};

Cloud::Ptr cloud_of(const std::vector<Vec3>& points) {
  auto c = std::make_shared<Cloud>();
  c->reserve(points.size());
  for (const Vec3& p : points)
    c->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
  return c;
}

Pose pose_of(const nlohmann::json& rows) {
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = rows.at(r).at(c).get<double>();
  return T;
}

std::unique_ptr<pcl::Registration<pcl::PointXYZ, pcl::PointXYZ>> make_method(
    const std::string& name, const Options& o) {
  if (name == "icp") {
    auto icp = std::make_unique<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
    icp->setMaxCorrespondenceDistance(o.max_distance);
    icp->setMaximumIterations(o.max_iterations);
    icp->setTransformationEpsilon(1e-10);
    return icp;
  }
  if (name == "gicp") {
    auto gicp =
        std::make_unique<pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
    gicp->setMaxCorrespondenceDistance(o.max_distance);
    gicp->setMaximumIterations(o.max_iterations);
    gicp->setTransformationEpsilon(1e-10);
    return gicp;
  }
  if (name == "ndt") {
    auto ndt = std::make_unique<pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ>>();
    ndt->setResolution(float(o.ndt_resolution));
    ndt->setStepSize(0.05);
    ndt->setMaximumIterations(o.max_iterations);
    ndt->setTransformationEpsilon(1e-6);
    return ndt;
  }
  throw evg::InputError("--methods", 0, name, "not icp, gicp or ndt");
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::size_t(std::ceil(q * double(v.size()))) - (q > 0 ? 1 : 0);
  return v[std::min(i, v.size() - 1)];
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw evg::InputError(a, 0, a, "needs a value");
      return argv[++i];
    };
    if (a == "--methods") {
      o.methods.clear();
      std::stringstream in(value());
      for (std::string m; std::getline(in, m, ',');) o.methods.push_back(m);
    } else if (a == "--max-distance") {
      o.max_distance = std::stod(value());
    } else if (a == "--ndt-resolution") {
      o.ndt_resolution = std::stod(value());
    } else if (a == "--out") {
      o.out = value();
    } else if (o.dir.empty() && a.rfind("--", 0) != 0) {
      o.dir = a;
    } else {
      throw evg::InputError(a, 0, a, "unknown argument (see the file's head for the usage)");
    }
  }
  if (o.dir.empty()) throw evg::InputError("STRESS_DIR", 0, "STRESS_DIR", "give the run's folder");
  if (!(o.max_distance > 0) || !(o.ndt_resolution > 0))
    throw evg::InputError("--max-distance", 0, "--max-distance", "distances must be positive");
  return o;
}

struct Row {
  std::string method, family;
  int level = 0;
  double t_m = 0, r_deg = 0;
  std::vector<double> worst_mm, seconds;
  int n = 0, ok = 0;
};

int run(const Options& o) {
  std::ifstream in(o.dir + "/registration.json");
  if (!in)
    throw evg::IoError(o.dir + "/registration.json",
                       "cannot open (run stress-registration --keep-maps)");
  const nlohmann::json run = nlohmann::json::parse(in);
  evg::mapper::RegisterParams params;
  params.samples = run.at("samples").get<std::size_t>();
  params.occupied_log_odds = run.value("occupied_log_odds", params.occupied_log_odds);
  for (const std::string& m : o.methods) (void)make_method(m, o);  // names checked first

  nlohmann::json out;
  out["format"] = "evgrid-registration-peers";
  out["stress_run"] = o.dir;
  out["max_correspondence_m"] = o.max_distance;
  out["ndt_resolution_m"] = o.ndt_resolution;
  out["max_iterations"] = o.max_iterations;
  out["trials"] = nlohmann::json::array();
  out["stops"] = nlohmann::json::array();
  std::map<std::string, Row> rows;  // key: method | family | level
  std::vector<std::string> order;
  for (const auto& stop : run.at("stops")) {
    const int s = stop.at("stop").get<int>();
    const std::string name = o.dir + "/stop" + std::to_string(s);
    const evg::DenseGrid<float> partial = evg::io::read_grid_f32(name + ".evg");
    const evg::DenseGrid<float> working = evg::io::read_grid_f32(name + "-others.evg");
    const Vec3 rig(stop.at("rig_m")[0].get<double>(), stop.at("rig_m")[1].get<double>(),
                   stop.at("rig_m")[2].get<double>());
    const std::vector<Vec3> judged =
        evg::mapper::occupied_cells_within(partial, rig, kRadiusMetres, params.occupied_log_odds);
    const Cloud::Ptr source = cloud_of(evg::mapper::select_samples(partial, params));
    const Cloud::Ptr target =
        cloud_of(evg::mapper::occupied_cells_within(working, rig, 1e9, params.occupied_log_odds));
    for (const std::string& m : o.methods) {
      auto reg = make_method(m, o);
      reg->setInputSource(source);
      const auto t0 = std::chrono::steady_clock::now();
      reg->setInputTarget(target);
      Cloud aligned;
      reg->align(aligned, Eigen::Matrix4f::Identity());  // from the truth: the method's bias
      const double prepare_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      Pose T = Pose::Identity();
      T.matrix() = reg->getFinalTransformation().cast<double>();
      const double bias_mm = 1e3 * evg::mapper::worst_displacement(T, Pose::Identity(), judged);
      out["stops"].push_back({{"stop", s},
                              {"method", m},
                              {"source_points", source->size()},
                              {"target_points", target->size()},
                              {"first_registration_seconds", prepare_s},
                              {"from_truth_worst_mm", bias_mm}});
      std::fprintf(stderr, "stop %d %s: %zu source, %zu target points; from the truth %.1f mm\n", s,
                   m.c_str(), source->size(), target->size(), bias_mm);
      for (const auto& t : run.at("trials")) {
        if (t.at("stop").get<int>() != s) continue;
        const Pose E = pose_of(t.at("injected_pose"));
        const auto start = std::chrono::steady_clock::now();
        reg->align(aligned, E.matrix().cast<float>());
        const double secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        T.matrix() = reg->getFinalTransformation().cast<double>();
        const double worst = evg::mapper::worst_displacement(T, Pose::Identity(), judged);
        const std::string family = t.at("family").get<std::string>();
        const int level = t.at("level").get<int>();
        const std::string key = m + "|" + family + "|" + std::to_string(level);
        if (!rows.count(key)) order.push_back(key);
        Row& r = rows[key];
        r.method = m;
        r.family = family;
        r.level = level;
        // The level's nominal sizes, as the stress run's summary states them.
        for (const auto& sr : run.at("summary"))
          if (sr.at("family") == family && sr.at("level") == level) {
            r.t_m = sr.at("injected_translation_m").get<double>();
            r.r_deg = sr.at("injected_rotation_deg").get<double>();
          }
        ++r.n;
        r.ok += worst <= kSuccessMetres;
        r.worst_mm.push_back(1e3 * worst);
        r.seconds.push_back(secs);
        out["trials"].push_back({{"method", m},
                                 {"stop", s},
                                 {"family", family},
                                 {"level", level},
                                 {"worst_displacement_m", worst},
                                 {"success", worst <= kSuccessMetres},
                                 {"converged", reg->hasConverged()},
                                 {"seconds", secs}});
      }
    }
  }
  out["summary"] = nlohmann::json::array();
  std::printf("%-6s %-32s %6s %6s %4s %7s %10s %10s %8s\n", "method", "family", "t cm", "r deg",
              "n", "success", "worst p50", "worst p90", "ms p50");
  for (const std::string& key : order) {
    const Row& r = rows.at(key);
    const double rate = r.n ? double(r.ok) / r.n : NAN;
    out["summary"].push_back(
        {{"method", r.method},
         {"family", r.family},
         {"level", r.level},
         {"injected_translation_m", r.t_m},
         {"injected_rotation_deg", r.r_deg},
         {"trials", r.n},
         {"successes", r.ok},
         {"success_rate", rate},
         {"worst_displacement_mm",
          {{"p50", percentile(r.worst_mm, 0.5)}, {"p90", percentile(r.worst_mm, 0.9)}}},
         {"seconds", {{"p50", percentile(r.seconds, 0.5)}}}});
    std::printf("%-6s %-32s %6.1f %6.1f %4d %6.0f%% %8.2fmm %8.2fmm %8.1f\n", r.method.c_str(),
                r.family.c_str(), 100 * r.t_m, r.r_deg, r.n, 100 * rate,
                percentile(r.worst_mm, 0.5), percentile(r.worst_mm, 0.9),
                1e3 * percentile(r.seconds, 0.5));
  }
  const std::string path = o.out.empty() ? o.dir + "/peers.json" : o.out;
  std::ofstream f(path);
  f << out.dump(1) << "\n";
  if (!f) throw evg::IoError(path, "cannot write");
  std::printf("wrote %s\n", path.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const evg::InputError& e) {
    std::fprintf(stderr, "pcl_registration_peer: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pcl_registration_peer: %s\n", e.what());
    return 1;
  }
}
