#include "shaderlamps/pipeline/render_job.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "shaderlamps/core/check.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/core/progress.h"
#include "shaderlamps/core/timer.h"
#include "shaderlamps/image/color.h"
#include "shaderlamps/image/image_io.h"
#include "shaderlamps/pipeline/frames_source.h"
#include "shaderlamps/pipeline/physical_scene.h"
#include "shaderlamps/render/gl_context.h"
#include "shaderlamps/render/gl_objects.h"
#include "shaderlamps/render/renderer.h"
#include "shaderlamps/shading/appearance.h"
#include "shaderlamps/shading/shading.h"

namespace shaderlamps {

int AutomaticShadowMapSize(const PhysicalScene& scene, const std::vector<VirtualLight>& lights,
                           const std::vector<PinholeCamera>& cameras, const std::vector<Rigid3d>& poses,
                           ShadowFilter filter) {
  SL_CHECK_EQ(cameras.size(), poses.size());
  constexpr int kGridX = 32, kGridY = 24;
  double finest_pixel = std::numeric_limits<double>::infinity();  // world size of a projector pixel
  for (size_t p = 0; p < cameras.size(); ++p) {
    const PinholeCamera& camera = cameras[p];
    const Rigid3d world_from_proj = poses[p].Inverse();
    std::vector<Ray> rays;
    for (int j = 0; j < kGridY; ++j) {
      for (int i = 0; i < kGridX; ++i) {
        const Vec2d pixel((i + 0.5) * camera.width / kGridX, (j + 0.5) * camera.height / kGridY);
        Ray ray;
        ray.origin = world_from_proj.translation.cast<float>();
        ray.direction = (world_from_proj.rotation * camera.Unproject(pixel)).cast<float>();  // unit depth
        rays.push_back(ray);
      }
    }
    std::vector<RayHit> hits(rays.size());
    scene.caster->IntersectBatch(rays, hits);
    std::vector<double> depths;
    for (const RayHit& hit : hits) {
      if (hit.hit) depths.push_back(hit.t);
    }
    if (depths.empty()) continue;
    std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
    finest_pixel = std::min(finest_pixel, depths[depths.size() / 2] / camera.fx);
  }
  if (!std::isfinite(finest_pixel)) return kMaxShadowMapSize;
  int size = kMinShadowMapSize;
  for (const VirtualLight& light : lights) {
    if (light.shadows) {
      size = std::max(size, std::min(ShadowMapSizeForEdgeWidth(scene.bounds, light, finest_pixel, filter), kMaxShadowMapSize));
    }
  }
  return size;
}

RendererOptions RendererOptionsFor(const Project& project, const PhysicalScene& scene,
                                   const std::vector<PinholeCamera>& cameras, const std::vector<Rigid3d>& poses) {
  RendererOptions options;
  options.shadow_filter = project.render.shadow_filter;
  options.shadow_map_size = project.render.shadow_map_size
                                ? *project.render.shadow_map_size
                                : AutomaticShadowMapSize(scene, project.appearance.lights, cameras, poses, options.shadow_filter);
  return options;
}

ViewerFrames RenderViewerFrames(ProjectorRenderer& renderer, const Project& project,
                                const std::vector<PinholeCamera>& cameras, const std::vector<Rigid3d>& poses,
                                const BlendResult& weights, const Vec3d& viewer_position,
                                std::optional<double> brightness) {
  ViewerFrames out;
  std::vector<ImageF> unscaled;
  std::vector<double> values;
  for (size_t p = 0; p < cameras.size(); ++p) {
    FrameOptions frame;
    frame.viewer_position = viewer_position;
    frame.theta_max_deg = project.render.theta_max_deg;
    frame.response = project.projectors[p].response;
    frame.weights = &weights.projectors[p].weight;
    frame.supersampling = project.render.supersampling;
    unscaled.push_back(renderer.RenderLinearFrame(cameras[p], poses[p], frame));
    for (float v : unscaled.back().values()) {
      if (v > 0) values.push_back(v);
    }
  }
  out.brightness = brightness ? *brightness : AutomaticBrightnessScale(values, project.render.clip_percentile);
  for (size_t p = 0; p < cameras.size(); ++p) {
    out.frames.push_back(renderer.EncodeFrame(unscaled[p], cameras[p], out.brightness, project.projectors[p].response));
    // What an 8-bit input receives: the drive dithered or rounded to 256 levels (the digital
    // twin then sees the same quantisation as the projector).
    if (project.render.frame_bits == 8) {
      Image16& frame = out.frames.back();
      frame = WidenTo16Bit(project.render.dither ? DitherTo8Bit(frame) : RoundTo8Bit(frame));
    }
    ImageF linear = std::move(unscaled[p]);
    for (float& v : linear.values()) v = static_cast<float>(v * out.brightness);
    out.linear.push_back(std::move(linear));
  }
  return out;
}

InputError ProjectGlResourceError(const Project& project, const GlResourceError& error) {
  return FileError(project.file,
                   std::string(error.what()) + "; lower the projectors' resolution, render.supersampling or render.shadow_map_size");
}

namespace {

// RunRenderJob less the project's name on a GlResourceError.
RenderJobReport RenderJob(const Project& project, const RenderJobOptions& options) {
  if (project.projectors.empty()) throw FileError(project.file, "has no projectors to render");
  Vec3d viewer;
  if (options.viewer_position) {
    viewer = *options.viewer_position;
  } else if (!project.viewers.empty()) {
    viewer = project.viewers[0].position;
  } else {
    throw FileError(project.file, "has no viewer: add one under \"viewers\" or pass --viewer x,y,z");
  }
  const PhysicalScene scene = BuildPhysicalScene(project);
  const std::vector<PinholeCamera> cameras = ProjectorCameras(project);
  const std::vector<Rigid3d> poses = ProjectorPoses(project);
  const ResolvedAppearance appearance = ResolveSceneAppearance(project, scene);

  // The GL context, then the output folder, so that a device or a folder that cannot be had
  // fails before anything is written or done.
  HeadlessGlContext context;
  const std::filesystem::path dir = options.out_dir;
  if (options.write_files) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw FileError(dir.string(), "cannot create directory: " + ec.message());
  }

  RenderJobReport report;
  report.gl_description = context.Description();
  const RendererOptions renderer_options = RendererOptionsFor(project, scene, cameras, poses);
  report.shadow_map_size = renderer_options.shadow_map_size;
  ProjectorRenderer renderer(scene.meshes, scene.reflectance, appearance, renderer_options);
  for (size_t i = 0; i < appearance.lights.size(); ++i) {
    if (renderer.ShadowMapFaces(i) == 6) report.cube_shadow_lights.push_back(static_cast<int>(i));
  }

  // Step 1: coverage of every projector (GL).
  ProgressReporter progress("render: coverage, weights, frames", 3);
  Timer timer;
  std::vector<Coverage> coverages;
  for (size_t p = 0; p < cameras.size(); ++p) {
    coverages.push_back(renderer.RenderCoverage(cameras[p], poses[p], project.render.theta_max_deg));
  }
  for (const std::string& warning : ProjectorsLightingNothing(project, coverages)) LogWarning("{}", warning);
  report.coverage_seconds = timer.ElapsedSeconds();
  progress.Advance();

  // Step 2: blend weights.
  timer.Restart();
  std::vector<BlendProjector> projectors;
  for (size_t p = 0; p < cameras.size(); ++p) projectors.push_back({cameras[p], poses[p], &coverages[p]});
  const BlendResult weights = ComputeBlendWeights(projectors, BlendWeightOptionsFor(project, *BlendMethodFromName(project.blend.method)));
  report.blend_seconds = timer.ElapsedSeconds();
  progress.Advance();

  // Steps 3 and 4: frames with one s for all projectors, encoded per projector.
  timer.Restart();
  const std::optional<double> fixed = options.brightness ? options.brightness : project.render.brightness;
  ViewerFrames frames = RenderViewerFrames(renderer, project, cameras, poses, weights, viewer, fixed);
  report.automatic_brightness = !fixed.has_value();
  report.brightness = frames.brightness;
  for (size_t p = 0; p < cameras.size(); ++p) {
    ProjectorFrame out;
    out.name = project.projectors[p].name;
    out.linear = std::move(frames.linear[p]);
    for (size_t i = 0; i < out.linear.num_pixels(); ++i) {
      const float* px = out.linear.data() + 3 * i;
      const bool lit = px[0] > 0 || px[1] > 0 || px[2] > 0;
      out.lit_pixels += lit;
      out.clipped_pixels += lit && (px[0] > 1 || px[1] > 1 || px[2] > 1);
    }
    out.frame = std::move(frames.frames[p]);
    out.weight = weights.projectors[p].weight;
    report.frames.push_back(std::move(out));
  }
  report.frame_seconds = timer.ElapsedSeconds();
  progress.Advance();
  progress.Finish();

  if (options.write_files) {
    nlohmann::json summary = {{"brightness", report.brightness}, {"automatic_brightness", report.automatic_brightness},
                              {"clip_percentile", project.render.clip_percentile},
                              {"frame_bits", project.render.frame_bits}, {"dither", project.render.dither},
                              {"shadow_map_size", report.shadow_map_size},
                              {"automatic_shadow_map_size", !project.render.shadow_map_size.has_value()},
                              {"shadow_filter", ShadowFilterName(project.render.shadow_filter)},
                              {"cube_shadow_lights", report.cube_shadow_lights},
                              {"gl", report.gl_description},
                              {"coverage_seconds", report.coverage_seconds}, {"blend_seconds", report.blend_seconds},
                              {"frame_seconds", report.frame_seconds}, {"viewer", {viewer.x(), viewer.y(), viewer.z()}},
                              {"source", FramesSource(project, scene, appearance)}};
    for (const ProjectorFrame& f : report.frames) {
      const std::string frame_path = (dir / ("frame_" + f.name + ".png")).string();
      if (project.render.frame_bits == 8) {
        WritePng(frame_path, RoundTo8Bit(f.frame));
      } else {
        WritePng(frame_path, f.frame);
      }
      WriteExr((dir / ("linear_" + f.name + ".exr")).string(), f.linear);
      WriteExr((dir / ("weight_" + f.name + ".exr")).string(), f.weight);
      summary["projectors"][f.name] = {{"lit_pixels", f.lit_pixels}, {"clipped_pixels", f.clipped_pixels}};
    }
    WriteJsonFile((dir / "render.json").string(), summary);
  }
  return report;
}

}  // namespace

RenderJobReport RunRenderJob(const Project& project, const RenderJobOptions& options) {
  try {
    return RenderJob(project, options);
  } catch (const GlResourceError& e) {
    throw ProjectGlResourceError(project, e);
  }
}

}  // namespace shaderlamps
