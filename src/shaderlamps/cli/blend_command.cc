#include <algorithm>
#include <cstdio>

#include <fmt/format.h>

#include "shaderlamps/cli/arguments.h"
#include "shaderlamps/cli/commands.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/pipeline/blend_job.h"

namespace shaderlamps {

int RunBlend(const BlendCommandOptions& options) {
  const auto method = BlendMethodFromName(options.method);
  if (!method) throw InputError("--method", fmt::format("'{}' is not one of paper, hard, edge, angle", options.method));
  CheckPathGiven("--out", options.out_dir);
  if (options.scanline_z) CheckWorldCoordinate("--scanline-z", *options.scanline_z);
  const Project project = ReadProject(options.project_file);
  BlendJobOptions job;
  job.out_dir = options.out_dir;
  job.method = *method;
  job.scanline_z = options.scanline_z;
  const BlendJobReport report = RunBlendJob(project, job);
  std::printf("%-16s %12s %14s\n", "projector", "lit pixels", "in overlaps");
  for (size_t p = 0; p < report.projector_names.size(); ++p) {
    std::printf("%-16s %12zu %13.1f%%\n", report.projector_names[p].c_str(), report.lit_pixels[p],
                100.0 * report.overlap_pixels[p] / std::max<size_t>(report.lit_pixels[p], 1));
  }
  std::printf("\n%-8s %26s %26s %10s\n", "method", "max neighbour change", "p99 neighbour change", "time");
  for (const BlendMethodSummary& m : report.methods) {
    std::printf("%-8s %26.4f %26.4f %8.0f ms%s\n", BlendMethodName(m.method).c_str(), m.stats.max_neighbour_change,
                m.stats.p99_neighbour_change, 1e3 * m.stats.seconds, m.method == *method ? "  (written)" : "");
  }
  LogInfo("wrote {}/weight_<projector>.exr|png, overlap_<projector>.png, scanline.csv|svg (z = {:.3f} m), blend.json",
          options.out_dir, report.scanline_z);
  return 0;
}

}  // namespace shaderlamps
