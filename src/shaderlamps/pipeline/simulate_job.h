// `shaderlamps simulate`: the digital twin of a project. The true projectors (the project's
// estimates changed by its "reality" section: true intrinsics, pose offsets, gains, curve,
// black level, vignetting) show the frames in frames_dir (frame_<projector>.png from
// `shaderlamps render`) onto the physical objects; every viewer's camera sees the result
// (direct light, interreflection, ambient light), and the target is the virtual appearance
// from the same viewer at the global brightness s of frames_dir/render.json. Writes, per
// viewer, perceived_<viewer>.exr/.png, target_<viewer>.exr/.png, delta_e_<viewer>.png and
// ratio_<viewer>.png, and metrics.json (the first viewer's figures at the top level,
// every viewer's under "viewers"). Frames that render.json says were made for another
// project, or for this one before an edit of its projectors, objects or appearance, are an
// InputError unless options.check_source is off; a render.json without that record (an
// earlier version's) gives a warning.
#pragma once

#include <string>
#include <vector>

#include "shaderlamps/scene/project.h"
#include "shaderlamps/shading/appearance.h"
#include "shaderlamps/simulate/view_metrics.h"

namespace shaderlamps {

struct SimulateJobOptions {
  std::string frames_dir = "out/frames";
  std::string out_dir = "out/sim";
  int num_threads = 0;
  // Checks frames_dir/render.json's "source" against the project (pipeline/frames_source.h):
  // frames made for another project, or for this one before an edit of its projectors,
  // objects or appearance, are an InputError. Off: such frames are measured against this project's target, as when
  // frames made for one appearance are compared with another's target.
  bool check_source = true;
};

struct ViewerSimulation {
  std::string name;
  ViewMetrics metrics;
  double seconds = 0;
};

struct SimulateJobReport {
  double brightness = 1.0;
  std::vector<ViewerSimulation> viewers;
};

// One viewer through the twin: perceived (the project's reality settings), target (at the
// global brightness s) and their comparison (with the target's white), with the heat maps.
// An InputError naming the project and the viewer where it sees none of the objects.
struct ViewerComparison {
  SimulationResult perceived;
  ImageF target;
  ViewMetrics metrics;
  ImageF delta_e_map, ratio_map;
};
ViewerComparison SimulateViewer(const SimulationScene& scene, const std::vector<TrueProjector>& projectors,
                                const ResolvedAppearance& appearance, const Project& project, const Viewer& viewer,
                                double brightness, int num_threads);

// The true projectors of a project (without frames): estimates changed by project.reality.
std::vector<TrueProjector> MakeTrueProjectors(const Project& project);

SimulateJobReport RunSimulateJob(const Project& project, const SimulateJobOptions& options);

}  // namespace shaderlamps
