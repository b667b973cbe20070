#include "command.hpp"

namespace evg::app {
std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}
}  // namespace evg::app
