#include "shaderlamps/cli/arguments.h"

#include <cmath>

#include <fmt/format.h>

#include "shaderlamps/core/error.h"
#include "shaderlamps/scene/project.h"

namespace shaderlamps {

void CheckPathGiven(const std::string& flag, const std::string& path) {
  if (path.empty()) throw InputError(flag, "expected a file or directory name, found an empty one");
}

void CheckWorldCoordinate(const std::string& flag, double metres) {
  if (!(std::abs(metres) <= kMaxWorldDistance)) {
    throw InputError(flag, fmt::format("expected a coordinate (metres) within {:g} m of the origin, found {}", kMaxWorldDistance, metres));
  }
}

}  // namespace shaderlamps
