#pragma once
// Shared by the batch command-line tests: a quick hallway manifest line, and whole files
// written and read.
#include <fstream>
#include <sstream>
#include <string>

namespace evg::test {

/// A manifest line of one quick hallway world without pictures.
inline std::string sim_line(const std::string& out, int seed) {
  return "simulate " + std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene --out " + out +
         " --quick --no-pictures --seed " + std::to_string(seed) + "\n";
}

inline void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

inline std::string bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace evg::test
