#include "shaderlamps/pipeline/evaluate_job.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "shaderlamps/calibration/calibrate.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/core/progress.h"
#include "shaderlamps/core/timer.h"
#include "shaderlamps/image/color.h"
#include "shaderlamps/image/colormap.h"
#include "shaderlamps/image/image_io.h"
#include "shaderlamps/pipeline/blend_job.h"
#include "shaderlamps/pipeline/physical_scene.h"
#include "shaderlamps/pipeline/render_job.h"
#include "shaderlamps/pipeline/simulate_job.h"
#include "shaderlamps/render/gl_context.h"
#include "shaderlamps/render/gl_objects.h"
#include "shaderlamps/render/renderer.h"
#include "shaderlamps/shading/appearance.h"

namespace shaderlamps {

namespace {

// RunEvaluateJob less the project's name on a GlResourceError.
ProjectEvaluation EvaluateJob(Project project, const EvaluateOptions& options) {
  ProjectEvaluation evaluation;
  evaluation.name = project.name;
  evaluation.dir = project.name;
  // The GL context (steps 2 to 4) first: a device that cannot be had fails before anything is written.
  HeadlessGlContext context;
  const std::filesystem::path dir = std::filesystem::path(options.out_dir) / project.name;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw FileError(dir.string(), "cannot create directory: " + ec.message());
  if (project.projectors.empty()) throw FileError(project.file, "has no projectors");
  if (project.viewers.empty()) throw FileError(project.file, "has no viewers");

  // Step 1: calibration. `truth` keeps the given poses (ground truth where fiducials exist),
  // `project` receives the estimates.
  Timer timer;
  Project truth = project;
  const PhysicalScene scene = BuildPhysicalScene(project);
  for (size_t p = 0; p < project.projectors.size(); ++p) {
    Projector& projector = project.projectors[p];
    evaluation.projectors.push_back(projector.name);
    if (projector.fiducials_file.empty()) continue;
    const std::vector<Correspondence> clicks = ReadFiducialsCsv(project.Resolve(projector.fiducials_file));
    // Projectors have square pixels and no skew; fixing both makes 20 clicks on a small
    // object determine the rest (focal length, lens shift, pose) much better.
    CalibrationOptions calibration;
    calibration.fix_skew = true;
    calibration.fix_aspect_ratio = true;
    const CalibrationResult result = CalibrateProjector(clicks, projector.width, projector.height, calibration);
    if (!result.report.success) {
      throw FileError(projector.fiducials_file, "calibration failed: " + result.report.failure);
    }
    CalibrationSummary summary;
    summary.projector = projector.name;
    summary.num_points = result.report.num_points;
    summary.num_inliers = result.report.num_inliers;
    summary.rms_px = result.report.rms_px;
    summary.max_px = result.report.max_px;
    if (truth.projectors[p].IsCalibrated()) {
      summary.centre_error_m = (result.proj_from_world->InverseOrigin() - truth.projectors[p].CentreInWorld()).norm();
    } else {
      truth.projectors[p].intrinsics = result.camera;
      truth.projectors[p].proj_from_world = result.proj_from_world;
    }
    projector.intrinsics = result.camera;
    projector.proj_from_world = result.proj_from_world;
    projector.report = result.report.ToJson();
    const std::string projector_file = (dir / ("projector_" + projector.name + ".json")).string();
    CheckCalibratedProjector(projector, projector_file);
    WriteJsonFile(projector_file, ProjectorToJson(projector));
    evaluation.calibration.push_back(summary);
  }
  evaluation.calibration_seconds = timer.ElapsedSeconds();
  for (Project* pr : {&project, &truth}) {
    if (options.projector_width > 0) {
      for (Projector& p : pr->projectors) p.Resize(options.projector_width);
    }
    if (options.viewer_width > 0) {
      for (Viewer& v : pr->viewers) {
        v.height = std::max(1, static_cast<int>(std::lround(v.height * double(options.viewer_width) / v.width)));
        v.width = options.viewer_width;
      }
    }
  }
  for (const Viewer& v : project.viewers) evaluation.viewers.push_back(v.name);

  // Step 2: coverage (GL) of the estimated projectors.
  timer.Restart();
  const std::vector<PinholeCamera> cameras = ProjectorCameras(project);
  const std::vector<Rigid3d> poses = ProjectorPoses(project);
  const ResolvedAppearance appearance = ResolveSceneAppearance(project, scene);
  ProjectorRenderer renderer(scene.meshes, scene.reflectance, appearance, RendererOptionsFor(project, scene, cameras, poses));
  std::vector<Coverage> coverages;
  for (size_t p = 0; p < cameras.size(); ++p) {
    coverages.push_back(renderer.RenderCoverage(cameras[p], poses[p], project.render.theta_max_deg));
  }
  for (const std::string& warning : ProjectorsLightingNothing(project, coverages)) LogWarning("{}", warning);
  std::vector<BlendProjector> blend_projectors;
  for (size_t p = 0; p < cameras.size(); ++p) blend_projectors.push_back({cameras[p], poses[p], &coverages[p]});
  evaluation.coverage_seconds = timer.ElapsedSeconds();

  std::vector<TrueProjector> true_projectors = MakeTrueProjectors(truth);
  const SimulationScene sim_scene = ToSimulationScene(scene);
  std::vector<BlendEvaluator> evaluators;

  // Steps 3 and 4, per blending method.
  ProgressReporter progress(project.name + ": blend, render, simulate",
                            static_cast<int64_t>(AllBlendMethods().size() * project.viewers.size()));
  for (BlendMethod method : AllBlendMethods()) {
    MethodEvaluation m;
    m.method = method;
    timer.Restart();
    BlendWeightOptions blend = BlendWeightOptionsFor(project, method);
    blend.num_threads = options.num_threads;
    BlendEvaluator evaluator;
    const BlendResult weights = ComputeBlendWeights(blend_projectors, blend, &evaluator);
    evaluators.push_back(std::move(evaluator));
    m.blend_seconds = timer.ElapsedSeconds();
    m.max_neighbour_change = weights.stats.max_neighbour_change;
    const std::string method_name = BlendMethodName(method);
    if (method == BlendMethod::kPaper) {
      for (size_t p = 0; p < cameras.size(); ++p) {
        WritePng((dir / ("weight_" + project.projectors[p].name + ".png")).string(),
                 ColorMap(weights.projectors[p].weight, 0.0, 1.0));
      }
    }
    for (size_t v = 0; v < project.viewers.size(); ++v) {
      const Viewer& viewer = project.viewers[v];
      // The frames for this viewer (the shading view), one brightness for all projectors.
      timer.Restart();
      const ViewerFrames rendered = RenderViewerFrames(renderer, project, cameras, poses, weights, viewer.position,
                                                       project.render.brightness);
      const double s = rendered.brightness;
      const std::vector<Image16>& frames = rendered.frames;
      if (method == BlendMethod::kPaper && v == 0) {
        for (size_t p = 0; p < cameras.size(); ++p) {
          WritePng((dir / ("frame_" + project.projectors[p].name + ".png")).string(), RoundTo8Bit(frames[p]));
        }
      }
      m.render_seconds += timer.ElapsedSeconds();

      // The twin: the true projectors show these frames.
      timer.Restart();
      for (size_t p = 0; p < true_projectors.size(); ++p) true_projectors[p].frame = &frames[p];
      const ViewerComparison c = SimulateViewer(sim_scene, true_projectors, appearance, project, viewer, s,
                                                options.num_threads);
      m.viewers.push_back(c.metrics);
      const ImageF& delta_e = c.delta_e_map;
      const ImageF& ratio = c.ratio_map;
      const SimulationResult& perceived = c.perceived;
      const ImageF& target = c.target;
      const double white = c.metrics.white;
      WritePng((dir / fmt::format("perceived_{}_{}.png", method_name, viewer.name)).string(), EncodeSrgb8(perceived.image, 1.0 / white));
      if (method == BlendMethod::kPaper) {
        WritePng((dir / fmt::format("target_{}.png", viewer.name)).string(), EncodeSrgb8(target, 1.0 / white));
        WritePng((dir / fmt::format("delta_e_{}.png", viewer.name)).string(), EncodeSrgb8(delta_e));
        WritePng((dir / fmt::format("ratio_{}.png", viewer.name)).string(), EncodeSrgb8(ratio));
      }
      m.simulate_seconds += timer.ElapsedSeconds();
      progress.Advance();
    }
    evaluation.methods.push_back(std::move(m));
    LogDebug("{}: {} done", project.name, method_name);
  }
  progress.Finish();
  evaluation.scanline_z = scene.bounds.min().z() + 0.2 * scene.bounds.sizes().z();
  WriteMethodScanline(*scene.caster, scene.bounds, evaluation.projectors, evaluators, evaluation.scanline_z, 400,
                      dir.string());
  return evaluation;
}

}  // namespace

ProjectEvaluation RunEvaluateJob(Project project, const EvaluateOptions& options) {
  try {
    return EvaluateJob(project, options);
  } catch (const GlResourceError& e) {
    throw ProjectGlResourceError(project, e);
  }
}

}  // namespace shaderlamps
