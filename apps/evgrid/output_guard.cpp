#include "output_guard.hpp"

#include <algorithm>
#include <filesystem>

#include "evg/core/error.hpp"

namespace evg::app {
namespace {

namespace fs = std::filesystem;

/// Absolute, with links and dot segments resolved as far as the path exists.
fs::path resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  return ec ? fs::absolute(path).lexically_normal() : p;
}

/// Whether `inner` is `outer` or lies below it, compared by whole path components.
bool within(const fs::path& inner, const fs::path& outer) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

}  // namespace

void refuse_outputs_over_inputs(const std::vector<NamedPath>& outputs,
                                const std::vector<NamedPath>& inputs) {
  for (std::size_t n = 0; n < outputs.size(); ++n) {
    const NamedPath& out = outputs[n];
    if (out.path.empty()) continue;
    const fs::path o = resolved(out.path);
    for (const NamedPath& in : inputs) {
      if (in.path.empty()) continue;
      const fs::path i = resolved(in.path);
      const char* clash = o == i         ? "is the input"
                          : within(o, i) ? "lies inside the input"
                          : within(i, o) ? "contains the input"
                                         : nullptr;
      if (clash)
        throw InputError(out.path, 0, out.key,
                         std::string(clash) + " " + in.path + " (" + in.key +
                             "): an output never overwrites an input");
    }
    for (std::size_t m = 0; m < n; ++m)
      if (!outputs[m].path.empty() && resolved(outputs[m].path) == o)
        throw InputError(out.path, 0, out.key, "is also the output " + outputs[m].key);
  }
}

}  // namespace evg::app
