// `shaderlamps evaluate`: the whole pipeline for one project, and the report people look at.
//   1. calibrate every projector that has a fiducials file (when the project also gives its
//      pose, that pose is the ground truth the estimate is measured against: synthetic or
//      surveyed set-ups);
//   2. GL coverage of every (estimated) projector, and blend weights for every method;
//   3. per method and viewer, every projector's frame with that viewer as the shading view,
//      one global brightness per (method, viewer);
//   4. the digital twin: the true projectors (ground truth + the reality section) show the
//      frames, each viewer looks, and the result is compared with the target.
// WriteReport turns one or more evaluations into DIR/index.html (static, images beside it)
// and DIR/metrics.json.
#pragma once

#include <string>
#include <vector>

#include "shaderlamps/blending/blend.h"
#include "shaderlamps/scene/project.h"
#include "shaderlamps/simulate/view_metrics.h"

namespace shaderlamps {

struct EvaluateOptions {
  std::string out_dir = "out/evaluate";  // this project's files go to out_dir/<project name>/
  int projector_width = 0;  // > 0: resize projectors (same field of view), for quick runs
  int viewer_width = 0;     // > 0: resize viewers
  int num_threads = 0;
};

struct CalibrationSummary {
  std::string projector;
  size_t num_points = 0, num_inliers = 0;
  double rms_px = 0, max_px = 0;
  double centre_error_m = -1;  // |estimated - true| centre, -1 without a ground truth
};

struct MethodEvaluation {
  BlendMethod method;
  double max_neighbour_change = 0;
  std::vector<ViewMetrics> viewers;  // the project's viewers, in order
  double blend_seconds = 0, render_seconds = 0, simulate_seconds = 0;
};

struct ProjectEvaluation {
  std::string name;
  std::string dir;  // where its files are, relative to the report
  std::vector<std::string> projectors, viewers;
  std::vector<CalibrationSummary> calibration;
  std::vector<MethodEvaluation> methods;  // AllBlendMethods() order
  double calibration_seconds = 0, coverage_seconds = 0;
  double scanline_z = 0;
};

ProjectEvaluation RunEvaluateJob(Project project, const EvaluateOptions& options);

void WriteReport(const std::string& out_dir, const std::vector<ProjectEvaluation>& evaluations,
                 const std::string& title);

}  // namespace shaderlamps
