// evgrid register: align a partial evidence grid (one stop's map) to a working grid and print
// the pose, how sure it is and which directions the partial map cannot fix.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/register/pose_text.hpp"
#include "evg/register/register.hpp"
#include "registration_report.hpp"
#include "terminal.hpp"

namespace evg::app {
namespace {

struct RegisterArgs {
  std::string partial, working, init, json_out, residual;
  std::size_t samples = mapper::RegisterParams{}.samples;
  float normalise = mapper::RegisterParams{}.normalised_log_odds;
};

void print_result(const mapper::RegisterResult& r, double prepare_s, double target_s) {
  const Vec3 t = r.T_working_partial.translation();
  const Vec3 rpy = mapper::roll_pitch_yaw(r.T_working_partial.linear()) * kDegPerRad;
  std::printf("T_working_partial: x %.4f y %.4f z %.4f m, roll %.3f pitch %.3f yaw %.3f deg\n",
              t.x(), t.y(), t.z(), rpy.x(), rpy.y(), rpy.z());
  const mapper::Mat6& c = r.covariance;
  std::printf(
      "sigma: x %.2f y %.2f z %.2f mm, roll %.3f pitch %.3f yaw %.3f deg "
      "(about the samples' centroid)\n",
      1e3 * std::sqrt(c(0, 0)), 1e3 * std::sqrt(c(1, 1)), 1e3 * std::sqrt(c(2, 2)),
      kDegPerRad * std::sqrt(c(3, 3)), kDegPerRad * std::sqrt(c(4, 4)),
      kDegPerRad * std::sqrt(c(5, 5)));
  std::printf("converged %s, %d iterations, %zu samples, mean P_working at the samples %.3f\n",
              r.converged ? "yes" : "no", r.iterations, r.samples, r.mean_probability);
  std::printf("time: registration %.1f ms (samples %.1f ms, working pyramid %.1f ms before it)\n",
              1e3 * r.seconds, 1e3 * prepare_s, 1e3 * target_s);
  std::printf("weak directions: %s\n", weak_text(r).c_str());
}

void run_register(const RegisterArgs& a) {
  mapper::RegisterParams params;
  params.samples = a.samples;
  params.normalised_log_odds = a.normalise;
  params.residual = parse_residual(a.residual);
  params.validate("--samples");
  const Pose init =
      a.init.empty() ? Pose::Identity() : mapper::parse_pose_argument(a.init, "--init");
  mapper::check_same_grid(io::read_grid_info(a.partial).spec, io::read_grid_info(a.working).spec,
                          a.partial, a.working);
  const DenseGrid<float> partial = io::read_grid_f32(a.partial);
  const DenseGrid<float> working = io::read_grid_f32(a.working);
  auto start = std::chrono::steady_clock::now();
  const mapper::PartialSamples samples = mapper::prepare_samples(partial, params);
  const double prepare_s = seconds_since(start);
  if (samples.points.size() < 6)
    throw InputError(
        a.partial, 0, "cells",
        "has " + std::to_string(samples.points.size()) + " occupied cells: too few to register");
  start = std::chrono::steady_clock::now();
  const mapper::RegistrationTarget target(working, params);
  const double target_s = seconds_since(start);
  const mapper::RegisterResult r = mapper::register_samples(target, samples, init, params);
  print_result(r, prepare_s, target_s);
  if (!a.json_out.empty()) {
    nlohmann::json j = result_json(r);
    j["partial"] = a.partial;
    j["working"] = a.working;
    j["init"] = pose_json(init);
    j["prepare_seconds"] = prepare_s;
    j["working_pyramid_seconds"] = target_s;
    j["weak_fraction"] = params.weak_fraction;
    write_json_file(a.json_out, j, 2);
    std::printf("wrote %s\n", a.json_out.c_str());
  }
}

const RegisterCommand kRegister{
    {"register", "Align a partial evidence grid to a working grid (6-DoF pose)", [](CLI::App& sub) {
       auto a = std::make_shared<RegisterArgs>();
       sub.add_option("partial", a->partial, "the partial map (.evg), e.g. one stop's")->required();
       sub.add_option("working", a->working, "the working map (.evg) of the same grid")->required();
       sub.add_option("--init", a->init,
                      "first guess of T_working_partial: x,y,z,roll,pitch,yaw (m, deg) or a file "
                      "with one line x y z qw qx qy qz (default: identity)");
       sub.add_option("--samples", a->samples, "cells of the partial map scored")
           ->default_val(a->samples);
       sub.add_option("--json", a->json_out,
                      "write the pose, information, covariance and weak directions here");
       add_residual_option(sub, a->residual);
       add_normalise_option(sub, a->normalise);
       sub.callback([a] { run_register(*a); });
     }}};

}  // namespace
}  // namespace evg::app
