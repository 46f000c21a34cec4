// Test helper: an example project of examples/ with smaller projectors and viewers (same
// fields of view), so that pipeline tests stay fast.
#pragma once

#include <cmath>
#include <string>

#include "shaderlamps/scene/project.h"

namespace shaderlamps {

inline Project SmallExample(const std::string& file, int projector_width, int viewer_width = 0) {
  Project project = ReadProject(std::string(SL_SOURCE_DIR) + "/examples/" + file);
  for (Projector& p : project.projectors) p.Resize(projector_width);
  if (viewer_width > 0) {
    for (Viewer& v : project.viewers) {
      v.height = static_cast<int>(std::lround(v.height * double(viewer_width) / v.width));
      v.width = viewer_width;
    }
  }
  return project;
}

}  // namespace shaderlamps
