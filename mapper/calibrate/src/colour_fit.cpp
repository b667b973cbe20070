// The one-parameter least-squares gamma curve through colour samples, with robust trimming.
#include <algorithm>
#include <cmath>

#include "evg/calibrate/colour_calibration.hpp"
#include "evg/core/colour_gamma.hpp"
#include "evg/core/error.hpp"

namespace evg::mapper {
namespace {

double sum_of_squares(const std::vector<ColourPair>& pairs, double gamma) {
  double s = 0;
  for (const ColourPair& p : pairs) {
    const double r = p.other - gamma_curve(p.reference, gamma);
    s += r * r;
  }
  return s;
}

/// Residuals in grey levels.
std::vector<double> residuals_grey(const std::vector<ColourPair>& pairs, double gamma) {
  std::vector<double> r;
  r.reserve(pairs.size());
  for (const ColourPair& p : pairs)
    r.push_back(255.0 * (p.other - gamma_curve(p.reference, gamma)));
  return r;
}

double median_abs(std::vector<double> v) {
  for (double& x : v) x = std::abs(x);
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

double fit_gamma(const std::vector<ColourPair>& pairs) {
  if (pairs.empty()) return 1.0;
  // Golden-section search over log gamma: each term (other - curve)^2 is unimodal in gamma
  // (the curve is monotone in it), and so in practice is their sum.
  double a = std::log(kMinColourGamma), b = std::log(kMaxColourGamma);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
  double f1 = sum_of_squares(pairs, std::exp(x1)), f2 = sum_of_squares(pairs, std::exp(x2));
  while (b - a > 1e-9) {
    if (f1 <= f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - phi * (b - a);
      f1 = sum_of_squares(pairs, std::exp(x1));
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + phi * (b - a);
      f2 = sum_of_squares(pairs, std::exp(x2));
    }
  }
  return std::exp(0.5 * (a + b));
}

io::ColourCalibration fit_colour_gammas(const ColourSamples& samples,
                                        const ColourCalibrationParams& params,
                                        ColourSamples* kept) {
  params.validate();
  const std::size_t n = samples.size();
  if (std::size_t(params.reference_camera) >= n)
    throw InputError("colour calibration", 0, "reference_camera",
                     std::to_string(params.reference_camera) + " is not a camera of the rig");
  io::ColourCalibration out;
  out.reference_camera = params.reference_camera;
  out.gamma.assign(n, Vec3(1, 1, 1));
  out.samples.assign(n, {0, 0, 0});
  out.rms_grey.assign(n, Vec3::Zero());
  if (kept) kept->assign(n, {});
  for (std::size_t c = 0; c < n; ++c) {
    if (int(c) == params.reference_camera) continue;
    for (std::size_t ch = 0; ch < 3; ++ch) {
      std::vector<ColourPair> pairs = samples[c][ch];
      if (int(pairs.size()) < params.min_samples) continue;  // too little to correct by
      double gamma = fit_gamma(pairs);
      // Points that one camera sees differently (occluded, a wrong range, an edge the
      // smoothness test missed) lie far off the curve: trim them and fit again.
      for (int round = 0; round < 3; ++round) {
        const std::vector<double> r = residuals_grey(pairs, gamma);
        const double bar = std::max(1.0, params.outlier_sigmas * 1.4826 * median_abs(r));
        std::vector<ColourPair> inliers;
        for (std::size_t i = 0; i < pairs.size(); ++i)
          if (std::abs(r[i]) <= bar) inliers.push_back(pairs[i]);
        if (int(inliers.size()) < params.min_samples) break;
        pairs = std::move(inliers);
        gamma = fit_gamma(pairs);
      }
      out.gamma[c][int(ch)] = gamma;
      out.samples[c][ch] = int(pairs.size());
      out.rms_grey[c][int(ch)] =
          std::sqrt(sum_of_squares(pairs, gamma) / double(pairs.size())) * 255.0;
      if (kept) (*kept)[c][ch] = std::move(pairs);
    }
  }
  return out;
}

}  // namespace evg::mapper
