#include "evg/io/trajectory_io.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "evg/core/error.hpp"

namespace evg::io {

std::string tum_line(double timestamp, const Pose& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Vec3 t = T.translation();
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", timestamp, t.x(),
                t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}

namespace {

/// The numbers of one line; a word that is not a number fails with its text.
std::vector<double> numbers_of(const std::string& line, const std::string& path, int line_no) {
  std::istringstream in(line);
  std::vector<double> values;
  std::string word;
  while (in >> word) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size())
      throw InputError(path, line_no, "", "'" + word + "' is not a number");
    if (!std::isfinite(v)) throw InputError(path, line_no, "", "'" + word + "' is not finite");
    values.push_back(v);
  }
  return values;
}

}  // namespace

std::vector<Pose> read_trajectory(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot open trajectory file");
  std::vector<Pose> poses;
  std::size_t columns = 0;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<double> v = numbers_of(line, path, line_no);
    if (v.size() != 7 && v.size() != 8)
      throw InputError(path, line_no, "",
                       "expected 8 numbers (timestamp tx ty tz qx qy qz qw) or 7 "
                       "(x y z qw qx qy qz), got " +
                           std::to_string(v.size()));
    if (columns != 0 && v.size() != columns)
      throw InputError(path, line_no, "",
                       "has " + std::to_string(v.size()) + " numbers where earlier lines have " +
                           std::to_string(columns));
    columns = v.size();
    // TUM: t x y z qx qy qz qw; short form: x y z qw qx qy qz.
    const Vec3 t = columns == 8 ? Vec3(v[1], v[2], v[3]) : Vec3(v[0], v[1], v[2]);
    const Eigen::Quaterniond q = columns == 8 ? Eigen::Quaterniond(v[7], v[4], v[5], v[6])
                                              : Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 0.01)
      throw InputError(path, line_no, "",
                       "quaternion norm " + std::to_string(q.norm()) + " is not 1");
    Pose T = Pose::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = t;
    poses.push_back(T);
  }
  if (in.bad()) throw IoError(path, "read failed");
  if (poses.empty()) throw InputError(path, 0, "", "holds no poses");
  return poses;
}

}  // namespace evg::io
