#include "evg/core/colour_gamma.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "evg/core/error.hpp"

namespace evg {

double gamma_curve(double c, double gamma) {
  return 1.0 - std::pow(1.0 - std::clamp(c, 0.0, 1.0), gamma);
}

std::array<std::uint8_t, 256> gamma_correction_table(double gamma) {
  std::array<std::uint8_t, 256> table{};
  for (int level = 0; level < 256; ++level)
    table[std::size_t(level)] =
        std::uint8_t(std::lround(255.0 * gamma_curve(level / 255.0, 1.0 / gamma)));
  return table;
}

void correct_colour(ImageU8& image, const Vec3& gamma) {
  if (image.channels != 3)
    throw ShapeError("correct_colour: needs 3 channels, got " + std::to_string(image.channels));
  if (gamma == Vec3(1, 1, 1)) return;
  const std::array<std::array<std::uint8_t, 256>, 3> tables = {gamma_correction_table(gamma[0]),
                                                               gamma_correction_table(gamma[1]),
                                                               gamma_correction_table(gamma[2])};
  for (std::size_t i = 0; i < image.data.size(); ++i) image.data[i] = tables[i % 3][image.data[i]];
}

void validate_colour_gammas(const std::vector<Vec3>& gammas, const std::string& file,
                            const std::string& key) {
  for (std::size_t cam = 0; cam < gammas.size(); ++cam)
    for (int ch = 0; ch < 3; ++ch) {
      const double g = gammas[cam][ch];
      if (!(std::isfinite(g) && g >= kMinColourGamma && g <= kMaxColourGamma)) {
        std::ostringstream why;
        why << "gamma " << g << " (channel "
            << "RGB"[ch] << ") is not in [" << kMinColourGamma << ", " << kMaxColourGamma << "]";
        throw InputError(file, 0, key + "[" + std::to_string(cam) + "]", why.str());
      }
    }
}

}  // namespace evg
