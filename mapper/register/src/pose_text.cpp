#include "evg/register/pose_text.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "evg/core/error.hpp"

namespace evg::mapper {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Splits on commas; every item must be a finite number. False when `text` is not such a list.
bool parse_numbers(const std::string& text, std::vector<double>& out) {
  std::stringstream in(text);
  std::string item;
  out.clear();
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      return false;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used != item.size() || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return !text.empty() && text.back() != ',';
}

}  // namespace

Pose parse_pose_argument(const std::string& value, const std::string& key) {
  std::vector<double> v;
  if (value.find(',') != std::string::npos || parse_numbers(value, v)) {
    if (!parse_numbers(value, v) || v.size() != 6)
      throw InputError("", 0, key,
                       "'" + value +
                           "' is not x,y,z,roll,pitch,yaw (six numbers: m, m, m, deg, "
                           "deg, deg)");
    return make_pose(Vec3(v[0], v[1], v[2]), v[5] * kDeg, v[4] * kDeg, v[3] * kDeg);
  }
  return read_pose_file(value, key);
}

Pose read_pose_file(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  if (!in)
    throw InputError(path, 0, key,
                     "cannot open the pose file (a pose is x,y,z,roll,pitch,yaw or a file with "
                     "one line x y z qw qx qy qz)");
  std::string line;
  int number = 0, found_line = 0;
  std::vector<double> v;
  while (std::getline(in, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::stringstream words(line);
    std::vector<double> w;
    std::string word;
    while (words >> word) {
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(word, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != word.size() || !std::isfinite(x))
        throw InputError(path, number, key, "'" + word + "' is not a number");
      w.push_back(x);
    }
    if (w.empty()) continue;
    if (found_line)
      throw InputError(path, number, key,
                       "a second pose line (line " + std::to_string(found_line) + " gave one)");
    if (w.size() != 7)
      throw InputError(path, number, key,
                       "expected 7 numbers x y z qw qx qy qz, got " + std::to_string(w.size()));
    v = w;
    found_line = number;
  }
  if (!found_line) throw InputError(path, 0, key, "holds no pose line (x y z qw qx qy qz)");
  Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (std::abs(q.norm() - 1.0) > 1e-3)
    throw InputError(path, found_line, key,
                     "the quaternion's norm is " + std::to_string(q.norm()) + ", not 1");
  Pose T = Pose::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Vec3(v[0], v[1], v[2]);
  return T;
}

Vec3 roll_pitch_yaw(const Mat3& R) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch).
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

}  // namespace evg::mapper
