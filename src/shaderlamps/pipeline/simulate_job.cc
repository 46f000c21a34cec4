#include "shaderlamps/pipeline/simulate_job.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "shaderlamps/core/error.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/core/progress.h"
#include "shaderlamps/core/timer.h"
#include "shaderlamps/image/color.h"
#include "shaderlamps/image/image_io.h"
#include "shaderlamps/pipeline/frames_source.h"
#include "shaderlamps/pipeline/physical_scene.h"
#include "shaderlamps/shading/appearance.h"

namespace shaderlamps {

ViewerComparison SimulateViewer(const SimulationScene& scene, const std::vector<TrueProjector>& projectors,
                                const ResolvedAppearance& appearance, const Project& project, const Viewer& viewer,
                                double brightness, int num_threads) {
  const SimulatedCamera camera{viewer.Camera(), viewer.CamFromWorld(), project.reality.exposure};
  SimulationOptions sim;
  sim.bounces = project.reality.bounces;
  sim.samples_per_pixel = project.reality.samples;
  sim.ambient_irradiance = project.reality.ambient;
  sim.supersampling = project.reality.supersampling;
  sim.num_threads = num_threads;
  ViewerComparison out;
  out.perceived = SimulatePerceived(scene, projectors, camera, sim);
  TargetOptions target_options;
  target_options.brightness = brightness;
  target_options.supersampling = project.reality.supersampling;
  target_options.num_threads = num_threads;
  out.target = RenderTarget(scene, appearance, camera, target_options);
  out.metrics = CompareToTarget(out.perceived, out.target, &out.delta_e_map, &out.ratio_map);
  if (out.metrics.object_pixels == 0) {
    const Vec3d& p = viewer.position;
    const Vec3d& t = viewer.target;
    throw FileError(project.file, fmt::format("viewer '{}' sees none of the objects from [{:g}, {:g}, {:g}] towards "
                                              "[{:g}, {:g}, {:g}] ({:g} degree field of view): there is nothing to compare",
                                              viewer.name, p.x(), p.y(), p.z(), t.x(), t.y(), t.z(), viewer.fov_deg));
  }
  return out;
}

std::vector<TrueProjector> MakeTrueProjectors(const Project& project) {
  const std::vector<PinholeCamera> cameras = ProjectorCameras(project);
  const std::vector<Rigid3d> poses = ProjectorPoses(project);
  std::vector<TrueProjector> projectors;
  for (size_t p = 0; p < cameras.size(); ++p) {
    TrueProjector t;
    t.name = project.projectors[p].name;
    t.camera = cameras[p];
    t.proj_from_world = poses[p];
    t.response = project.projectors[p].response;
    for (const TrueProjectorSettings& s : project.reality.projectors) {
      if (s.name != t.name) continue;
      if (s.intrinsics) t.camera = *s.intrinsics;
      // Perturb the pose: rotate the projector frame, then move its centre.
      const Vec3d r = s.rotation_offset_deg * (kPi / 180.0);
      const Eigen::Quaterniond rotation = Eigen::AngleAxisd(r.z(), Vec3d::UnitZ()) *
                                          Eigen::AngleAxisd(r.y(), Vec3d::UnitY()) *
                                          Eigen::AngleAxisd(r.x(), Vec3d::UnitX());
      const Vec3d centre = t.proj_from_world.InverseOrigin() + s.position_offset;
      const Eigen::Quaterniond proj_from_world_rotation = rotation * t.proj_from_world.rotation;
      t.proj_from_world = Rigid3d(proj_from_world_rotation, -(proj_from_world_rotation * centre));
      if (s.gain) t.response.gain = *s.gain;
      if (s.gamma) t.response.gamma = *s.gamma;
      if (s.black_level) t.response.black_level = *s.black_level;
      if (s.max_intensity) t.response.max_intensity = *s.max_intensity;
      t.vignetting = s.vignetting;
    }
    projectors.push_back(t);
  }
  return projectors;
}

SimulateJobReport RunSimulateJob(const Project& project, const SimulateJobOptions& options) {
  if (project.viewers.empty()) throw FileError(project.file, "has no viewers to simulate (add \"viewers\")");
  const std::filesystem::path frames = options.frames_dir, out = options.out_dir;
  SimulateJobReport report;
  const std::string render_json = (frames / "render.json").string();
  const nlohmann::json render_summary_json = ReadJsonFile(render_json);  // outlives its reader
  const JsonReader render_summary(render_summary_json, render_json);
  report.brightness = render_summary.GetDouble("brightness");
  if (!(std::isfinite(report.brightness) && report.brightness > 0)) {
    render_summary.Child("brightness").Fail(fmt::format("expected a finite number > 0, found {}", report.brightness));
  }

  const PhysicalScene scene = BuildPhysicalScene(project);
  const ResolvedAppearance appearance = ResolveSceneAppearance(project, scene);
  if (options.check_source) {
    if (const std::optional<JsonReader> source = render_summary.OptionalChild("source")) {
      CheckFramesSource(*source, FramesSource(project, scene, appearance), project);
    } else {
      LogWarning("{}: has no \"source\" (an earlier version's render): cannot check that the frames are this project's",
                 render_json);
    }
  }
  std::vector<TrueProjector> projectors = MakeTrueProjectors(project);
  std::vector<Image16> frame_images;
  frame_images.reserve(projectors.size());
  for (const TrueProjector& p : projectors) {
    const std::string path = (frames / ("frame_" + p.name + ".png")).string();
    frame_images.push_back(ReadPng16(path));
    if (frame_images.back().width() != p.camera.width || frame_images.back().height() != p.camera.height) {
      throw FileError(path, fmt::format("is {}x{}, expected the projector's {}x{}", frame_images.back().width(),
                                        frame_images.back().height(), p.camera.width, p.camera.height));
    }
  }
  for (size_t p = 0; p < projectors.size(); ++p) projectors[p].frame = &frame_images[p];

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw FileError(out.string(), "cannot create directory: " + ec.message());
  const SimulationScene sim_scene = ToSimulationScene(scene);
  nlohmann::json summary;
  ProgressReporter progress("simulate", static_cast<int64_t>(project.viewers.size()));
  for (const Viewer& v : project.viewers) {
    Timer timer;
    const ViewerComparison c = SimulateViewer(sim_scene, projectors, appearance, project, v, report.brightness,
                                              options.num_threads);
    ViewerSimulation result{v.name, c.metrics, timer.ElapsedSeconds()};
    const SimulationResult& perceived = c.perceived;
    const ImageF& target = c.target;
    const double white = c.metrics.white;
    WriteExr((out / ("perceived_" + v.name + ".exr")).string(), perceived.image);
    WriteExr((out / ("target_" + v.name + ".exr")).string(), target);
    WritePng((out / ("perceived_" + v.name + ".png")).string(), EncodeSrgb8(perceived.image, 1.0 / white));
    WritePng((out / ("target_" + v.name + ".png")).string(), EncodeSrgb8(target, 1.0 / white));
    WritePng((out / ("delta_e_" + v.name + ".png")).string(), EncodeSrgb8(c.delta_e_map));
    WritePng((out / ("ratio_" + v.name + ".png")).string(), EncodeSrgb8(c.ratio_map));
    nlohmann::json jv = ViewMetricsToJson(result.metrics);
    jv["seconds"] = result.seconds;
    summary["viewers"][v.name] = jv;
    report.viewers.push_back(result);
    progress.Advance();
  }
  progress.Finish();
  const nlohmann::json first = ViewMetricsToJson(report.viewers[0].metrics);  // outlives the loop's proxy
  for (const auto& [key, value] : first.items()) summary[key] = value;
  summary["brightness"] = report.brightness;
  WriteJsonFile((out / "metrics.json").string(), summary);
  return report;
}

}  // namespace shaderlamps
