#pragma once
// An output never overwrites an input: each command names its outputs and inputs before it
// reads or writes anything, and a clash is a user error (exit 2) naming the option.
#include <string>
#include <utility>
#include <vector>

namespace evg::app {

/// One path of a command and the option (or argument) that named it; empty paths are ignored.
struct NamedPath {
  std::string key;
  std::string path;
};

/// Throws evg::InputError naming the output's key when an output is an input, lies inside an
/// input folder (e.g. a grid written into the data set), or contains an input (e.g. a data set
/// folder around its own scene file), or when two outputs are the same path.
void refuse_outputs_over_inputs(const std::vector<NamedPath>& outputs,
                                const std::vector<NamedPath>& inputs);

}  // namespace evg::app
