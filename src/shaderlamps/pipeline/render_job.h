// `shaderlamps render`: every projector's frame for a project. Per projector the GL coverage
// pass, then blend weights across projectors (the project's method), the frame pass with the
// viewer as the shading view, one global brightness s for all projectors (automatic: the
// clip percentile of the required linear values maps to 1; or the project's / the caller's),
// and the encoding through each projector's response. Writes into out_dir:
//   frame_<projector>.png   RGB drive values, what the projector shows: 16 bits per channel,
//                           or 8 with the project's render.frame_bits 8 (dithered unless
//                           render.dither is false)
//   linear_<projector>.exr  the linear values s * v (emitted fraction of full white)
//   weight_<projector>.exr  the blend weights used
//   render.json             s, clipped pixels per projector, times, and what the frames were
//                           made from (pipeline/frames_source.h), which `simulate` checks
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "shaderlamps/blending/blend.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/scene/project.h"

namespace shaderlamps {

class GlResourceError;  // render/gl_objects.h

struct RenderJobOptions {
  std::string out_dir = "out/frames";
  std::optional<Vec3d> viewer_position;  // default: the project's first viewer
  std::optional<double> brightness;      // default: the project's, else automatic
  bool write_files = true;
};

struct ProjectorFrame {
  std::string name;
  Image16 frame;          // drive values, row 0 = top; multiples of 257 for 8-bit frames
  ImageF linear;          // s * v
  ImageF weight;
  size_t lit_pixels = 0;
  size_t clipped_pixels = 0;  // some channel needed more than full white
};

struct RenderJobReport {
  double brightness = 1.0;  // the global s used
  bool automatic_brightness = true;
  std::vector<ProjectorFrame> frames;
  int shadow_map_size = 0;  // texels per side of the lights' shadow maps (the project's, or automatic)
  // The lights (indices into the appearance's) whose shadow map is a cube map, six faces of
  // shadow_map_size² (render/renderer.h ShadowMapIsCube: point lights among the objects).
  std::vector<int> cube_shadow_lights;
  double coverage_seconds = 0, blend_seconds = 0, frame_seconds = 0;
  std::string gl_description;
};

// A GL that cannot hold the targets, textures or shadow maps the project needs is an
// InputError naming the project (ProjectGlResourceError).
RenderJobReport RunRenderJob(const Project& project, const RenderJobOptions& options);

// The one line for a project the GL cannot hold (render/gl_objects.h GlResourceError): the
// project file, what could not be allocated, and what to lower.
InputError ProjectGlResourceError(const Project& project, const GlResourceError& error);

class ProjectorRenderer;
struct PhysicalScene;
struct RendererOptions;

// The shadow map size for render.shadow_map_size "auto": each shadowed light's narrowest
// filtered edge (render/renderer.h ShadowEdgeWidth, at the scene's centre; a cube map's at
// the bounding radius from the light) one projector pixel wide where the finest projector
// meets the scene, a pixel's size there taken as the median depth over rays through a
// 32 x 24 grid of its pixels (Embree) divided by its focal length; the largest over the
// lights, within kMinShadowMapSize..kMaxShadowMapSize (the largest where no projector sees
// the scene, the smallest where no light casts shadows), for the edges of `filter` (the
// bilinear filter's are half the tent's texels wide, so its map is half as many texels per
// side). Finer maps would draw and read more texels for edges sharper than a projector pixel
// shows (and alias them).
int AutomaticShadowMapSize(const PhysicalScene& scene, const std::vector<VirtualLight>& lights,
                           const std::vector<PinholeCamera>& cameras, const std::vector<Rigid3d>& poses,
                           ShadowFilter filter = ShadowFilter::kTent);

// The renderer options a project asks for: render.shadow_filter, and render.shadow_map_size
// or, where it is not set, the automatic size for the projectors and that filter. Shared by
// the render and evaluate jobs.
RendererOptions RendererOptionsFor(const Project& project, const PhysicalScene& scene,
                                   const std::vector<PinholeCamera>& cameras, const std::vector<Rigid3d>& poses);

struct ViewerFrames {
  double brightness = 1.0;      // the global s used
  std::vector<ImageF> linear;   // s * v per projector
  std::vector<Image16> frames;  // drive values per projector (8-bit levels x 257 for 8-bit frames)
};

// Every projector's frame for one viewer position (the shading view), with one global
// brightness s for all of them: `brightness` if given, else the project's clip percentile of
// all projectors' linear values. Shared by the render and evaluate jobs.
ViewerFrames RenderViewerFrames(ProjectorRenderer& renderer, const Project& project,
                                const std::vector<PinholeCamera>& cameras, const std::vector<Rigid3d>& poses,
                                const BlendResult& weights, const Vec3d& viewer_position,
                                std::optional<double> brightness);

}  // namespace shaderlamps
