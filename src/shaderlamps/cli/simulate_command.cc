#include <cstdio>

#include "shaderlamps/cli/arguments.h"
#include "shaderlamps/cli/commands.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/pipeline/simulate_job.h"

namespace shaderlamps {

int RunSimulate(const SimulateCommandOptions& options) {
  CheckPathGiven("--frames", options.frames_dir);
  CheckPathGiven("--out", options.out_dir);
  const Project project = ReadProject(options.project_file);
  SimulateJobOptions job;
  job.frames_dir = options.frames_dir;
  job.out_dir = options.out_dir;
  job.check_source = !options.any_frames;
  const SimulateJobReport report = RunSimulateJob(project, job);
  std::printf("%-12s %9s %7s %10s %10s %8s %9s %8s\n", "viewer", "PSNR dB", "SSIM", "dE mean", "dE p95", "seam", "coverage", "time");
  for (const ViewerSimulation& v : report.viewers) {
    std::printf("%-12s %9.2f %7.4f %10.3f %10.3f %8.3f %9.3f %6.2f s\n", v.name.c_str(), v.metrics.psnr_db, v.metrics.ssim,
                v.metrics.delta_e_mean, v.metrics.delta_e_p95, v.metrics.seam_score, v.metrics.coverage, v.seconds);
  }
  LogInfo("wrote {}/perceived_*, target_*, delta_e_*, ratio_* and metrics.json", options.out_dir);
  return 0;
}

}  // namespace shaderlamps
