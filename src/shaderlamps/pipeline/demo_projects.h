// The demo's built-in projects: the example projects of examples/ (embedded at build time,
// so the binary needs no data files) turned into realistic evaluations: about 20 fiducials
// per projector clicked with 0.5 px noise and one mis-click (the system calibrates from
// them; the example's pose is the ground truth), a 10 % colour-gain mismatch on the second
// projector, and interreflection on.
#pragma once

#include <string>
#include <vector>

#include "shaderlamps/core/embedded_file.h"
#include "shaderlamps/scene/project.h"

namespace shaderlamps {

// examples/*.json as embedded files.
const std::vector<EmbeddedFile>& EmbeddedExampleProjects();

struct DemoProjectOptions {
  std::string work_dir;     // fiducial CSVs are written to work_dir/<project>/
  int interreflection_samples = 16;
};

// "vase_2proj", "palace_3proj", "wall_occluder_2proj", ready for RunEvaluateJob.
std::vector<Project> MakeDemoProjects(const DemoProjectOptions& options);

}  // namespace shaderlamps
