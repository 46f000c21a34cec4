#include <filesystem>

#include "shaderlamps/cli/arguments.h"
#include "shaderlamps/cli/commands.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/core/timer.h"
#include "shaderlamps/pipeline/evaluate_job.h"

namespace shaderlamps {

void PrintEvaluation(const ProjectEvaluation& e);  // demo_command.cc

int RunEvaluate(const EvaluateCommandOptions& options) {
  Timer timer;
  CheckPathGiven("--out", options.out_dir);
  const Project project = ReadProject(options.project_file);
  EvaluateOptions evaluate;
  evaluate.out_dir = options.out_dir;
  if (options.quick) {
    evaluate.projector_width = 256;
    evaluate.viewer_width = 160;
  }
  const ProjectEvaluation evaluation = RunEvaluateJob(project, evaluate);
  PrintEvaluation(evaluation);
  WriteReport(options.out_dir, {evaluation}, "shaderlamps evaluate: " + project.name);
  LogInfo("evaluated in {:.1f} s; open {}/index.html", timer.ElapsedSeconds(), options.out_dir);
  return 0;
}

}  // namespace shaderlamps
