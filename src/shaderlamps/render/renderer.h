// The projector renderer (paper §3-4): for one projector, a coverage pass (what each pixel
// lights, as blending/ needs it) and the frame pass (deferred: a geometry pass, then per pixel
// the virtual appearance with the viewer as the shading view, virtual shadows from shadow
// maps with filtered edges, radiance adjustment, blend weights), then an encoding pass
// (global brightness, the projector's response, lens pre-distortion) to the 16-bit frame the
// projector shows. The formulas are shading/'s.
//
// Needs a current OpenGL 4.5 core context (HeadlessGlContext, or a window's) for its whole
// life. Meshes are in the world frame; images come back with row 0 = top.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "shaderlamps/blending/coverage.h"
#include "shaderlamps/geometry/triangle_mesh.h"
#include "shaderlamps/image/image.h"
#include "shaderlamps/shading/appearance.h"

namespace shaderlamps {

struct FrameOptions {
  Vec3d viewer_position = Vec3d::Zero();  // the shading view
  double theta_max_deg = 60.0;
  ProjectorResponse response;
  const ImageF* weights = nullptr;  // 1 channel at the projector's resolution; null = all 1
  int supersampling = 1;            // k x k samples per pixel, box-filtered
};

struct RendererOptions {
  // Texels per side of each light's shadow map, of each face of a cube map
  // (1..GL_MAX_TEXTURE_SIZE, CheckError otherwise), which frames the scene as
  // ShadowTexelWidth says. The jobs pass a project's render.shadow_map_size or pipeline's
  // automatic size for the projectors.
  int shadow_map_size = 4096;
  // How the shading pass filters the shadow edges (scene/project.h ShadowFilter): the tent
  // over 3 x 3 texels, or one bilinear tap (a quarter of the lookups; ShadowEdgeWidth halves).
  ShadowFilter shadow_filter = ShadowFilter::kTent;
  // Projector views (camera and pose) whose frame keeps its view-independent factors on the
  // GPU (frame.frag's a and S: the radiance adjustment, and per light its shadows, n.l and
  // fall-off; 16 bytes per pixel, 20 with four lights) with the view's geometry pass (16
  // bytes per pixel and the depth) and its last weights (4 bytes per pixel, and a copy in
  // memory). A frame of a kept view then draws no geometry and no shadow lookups, only the
  // lobes, the diffuse sum and the encoding per pixel, where it differs from the view's last
  // frame in any of: the viewer position (a tracked viewer in a live show), the brightness,
  // the weights (compared bit for bit, uploaded again when they differ), the response (its
  // maximum intensity, gain and curve) and the lights' intensities (SetLights). A change of
  // theta_max shades the factors anew from the kept geometry pass; lights that moved
  // (SetLights) shade their own factors anew (their shadow lookups), the others' kept. Least
  // recently used views make room; 0 draws everything every frame. Not with supersampling.
  int cached_views = 4;
  // Distinct texture sizes (width x height) whose textures the frame's shading pass samples,
  // once per covered pixel, from coordinates the geometry pass stores (deferred texturing),
  // instead of the geometry pass at each fragment it draws: at most 8, and at most
  // GL_MAX_TEXTURE_IMAGE_UNITS - 16 (render/material_textures.h). Textures of further sizes
  // are sampled in the geometry pass; 0 samples every texture there.
  int deferred_texture_sizes = 8;
  // The frame's shading pass leaves out, by a stencil test before its shader, the pixels
  // whose surface faces away from the projector or lies beyond theta_max (a third of the
  // palace's from the benchmarked projector), which it would give 0: the geometry pass writes
  // each pixel's level of cos theta_p as its stencil value. Where the GL has
  // GL_ARB_shader_stencil_export (Mesa's drivers, llvmpipe among them; not NVIDIA's), else
  // ignored. The frames are the same bit for bit either way; false is for comparing.
  bool skip_unlit_pixels = true;
  // A frame encoded in one pass (RenderEncodedFrame without lens distortion) is written by the
  // shading pass as 16-bit drive values straight into a GL buffer laid out as Image16 (rgb,
  // rows top first), cleared to 0 and read back in one copy, instead of into an RGBA16
  // texture cleared, read back and repacked into rgb: on llvmpipe, which clears such a
  // texture pixel by pixel, about 3 ms less of a 1920x1080 frame's 28. The encoding pass
  // (a distorted lens, EncodeFrame) writes its every pixel into the buffer, uncleared. Where
  // the frame would hold more values than the GL's texel buffers (GL_MAX_TEXTURE_BUFFER_SIZE,
  // 3 per pixel), the texture. The frames are the same bit for bit either way; false is for
  // comparing.
  bool write_frames_to_buffer = true;
  // Times each pass (PassTimes, LastPassTimes), waiting for the GL to finish (glFinish)
  // before and after it: for a breakdown of where a frame's time goes (bench/render_bench),
  // not for a show, whose frames it slows by the waits. GL timer queries would not wait, but
  // llvmpipe's (Mesa 22.3) measure only the last tiles its threads drew.
  bool time_passes = false;
};

// The wall time of each pass in milliseconds, with RendererOptions::time_passes (all 0
// without), 0 for a pass that was not drawn: from the GL having finished the work before the
// pass to its having finished the pass, so on a CPU driver such as llvmpipe the calling
// thread's vertex processing and binning with its threads' drawing, on a GPU the time to
// submit and execute it. Not the read back of the frame.
struct PassTimes {
  double shadow_maps_ms = 0;  // the shadow maps the last SetLights (or the constructor) drew, 0 where it drew none
  // The last frame's (RenderLinearFrame, RenderEncodedFrame, EncodeFrame) or bare render's
  // (RenderAlbedo, whose one pass counts as its geometry pass):
  double geometry_ms = 0;  // 0 for a frame of a kept view (its geometry pass is kept)
  double shading_ms = 0;   // frame.frag's pass, once per covered pixel
  double encoding_ms = 0;  // the separate encoding pass (lens pre-distortion, EncodeFrame)
  double clear_ms = 0;     // the clearing of the targets it draws its output into to 0 (the bare render's: and its depth)
  // The pixels (of supersampled frames, samples) that the last frame's shading pass shaded:
  // those the depth and stencil tests let through (a GL occlusion query), 0 where no shading
  // pass was drawn.
  int64_t shaded_pixels = 0;
};

// A light's shadow map frames the scene: a point light's as a cone about the scene's bounding
// sphere (`bounds`' centre and half diagonal), a directional light's orthographically, the
// smallest square about the centre that holds `bounds`' corners (the view turned about the
// light's direction to make it so). A point light among the objects
// (ShadowMapIsCube: so near the sphere's centre that the cone would be wider than 120
// degrees, or inside the sphere) has a cube map instead: six square faces about the light,
// each a 90-degree view along a world axis widened by a guard band of 2 texels per side (so
// that the filter's taps near a face's edge read that face), `size` texels per side each. A
// spot light's frames its own cone (the outer one about its axis, float depth, also from
// among the objects) where that is at most 60 degrees each side and narrower than the point
// light's cone would be, and is otherwise the point light's.
// ShadowTexelWidth: the width on the scene of one texel of a map of `size` texels per side,
// at the sphere's centre (for a point light at its distance from the light, at least the
// radius; for a cube map along a face's axis at that distance). frame.frag's filter turns
// from lit to shadowed over ShadowEdgeTexels across an edge along the map's rows or columns
// (the tent over 3 x 3 texels: 2, up to 2 sqrt 2 across a diagonal edge; one bilinear tap: 1,
// up to sqrt 2): ShadowEdgeWidth is the narrowest, that many texels wide;
// ShadowMapSizeForEdgeWidth is the size whose narrowest edge is `edge_width` wide there
// (rounded up, at most INT_MAX).
bool ShadowMapIsCube(const Box3d& bounds, const VirtualLight& light);
double ShadowEdgeTexels(ShadowFilter filter);
double ShadowTexelWidth(const Box3d& bounds, const VirtualLight& light, int size);
double ShadowEdgeWidth(const Box3d& bounds, const VirtualLight& light, int size, ShadowFilter filter = ShadowFilter::kTent);
int ShadowMapSizeForEdgeWidth(const Box3d& bounds, const VirtualLight& light, double edge_width,
                              ShadowFilter filter = ShadowFilter::kTent);

class ProjectorRenderer {
 public:
  // meshes[i] with reflectance[i]; appearance.materials[i] matches meshes[i]'s groups. At most
  // kMaxVirtualLights lights and 16384 materials over all meshes (CheckError otherwise).
  ProjectorRenderer(const std::vector<TriangleMesh>& meshes, const std::vector<double>& reflectance,
                    const ResolvedAppearance& appearance, const RendererOptions& options = {});
  ~ProjectorRenderer();
  ProjectorRenderer(const ProjectorRenderer&) = delete;
  ProjectorRenderer& operator=(const ProjectorRenderer&) = delete;

  // Replaces the virtual lights (at most kMaxVirtualLights, of any types, positions, intensities
  // and shadow flags): the shadow maps of lights that moved (or are new) are drawn again, at
  // RendererOptions::shadow_map_size; a light whose intensity alone changed keeps its map.
  // The kept parts' view-independent factors hold where the lights changed only their
  // intensities (a dimming or colour-changing light: no shadow map and no part drawn again).
  // A light that changed otherwise (moved, turned, its cone or shadows changed) has its own
  // factor shaded anew at each kept view's next frame, from the view's kept geometry pass
  // (no geometry drawn but its shadow map); a change in the number of lights shades them
  // all. A moving virtual light is a SetLights per frame.
  void SetLights(const std::vector<VirtualLight>& lights);

  // The GL producer of Coverage (same fields as ComputeCoverageRayCast).
  Coverage RenderCoverage(const PinholeCamera& camera, const Rigid3d& proj_from_world, double theta_max_deg);

  // Unscaled linear values v (global brightness s = 1), 3 channels, 0 where unlit.
  ImageF RenderLinearFrame(const PinholeCamera& camera, const Rigid3d& proj_from_world, const FrameOptions& options);

  // Drive values: s * v through the response, pre-distorted for the camera's lens.
  Image16 EncodeFrame(const ImageF& linear, const PinholeCamera& camera, double brightness,
                      const ProjectorResponse& response);

  // The frame pass and the encoding in one go, the linear frame staying on the GPU: for a
  // known global brightness (set by the user, or kept from the previous frame as a live show
  // does). Without lens distortion the frame shader encodes its own output (one pass);
  // with it, an encoding pass pre-distorts. Supersampling is not applied here. Equals
  // EncodeFrame(RenderLinearFrame(...)).
  Image16 RenderEncodedFrame(const PinholeCamera& camera, const Rigid3d& proj_from_world,
                             const FrameOptions& options, double brightness);
  // The same into `frame`, whose storage is reused when it has the size: a live show's loop
  // then allocates nothing per frame (with glibc, a new multi-megabyte image per frame can
  // cost more page faults than the frame costs to draw).
  void RenderEncodedFrame(const PinholeCamera& camera, const Rigid3d& proj_from_world, const FrameOptions& options,
                          double brightness, Image16* frame);

  // Whether the last frame drawn (RenderLinearFrame, RenderEncodedFrame) used its view's kept
  // view-independent part (RendererOptions::cached_views) instead of shading it.
  bool LastFrameReusedPart() const;
  // The lights (bit i for light i) whose view-independent factors the last frame shaded: all
  // for a frame without a kept part or with one shaded anew, none for a part reused, those
  // that moved (SetLights) since the view's last frame where others did not.
  unsigned LastFrameShadedLights() const;
  // The times of the last frame's passes and of the last shadow maps drawn
  // (RendererOptions::time_passes).
  PassTimes LastPassTimes() const;

  // The world distance a shadow lookup moves `point` along its normal for light `i` (0 for a
  // light without shadows): 3 texels of the map where the point is, so for a point light in
  // proportion to the point's depth along the light's view (its clip w; for a cube map its
  // face's), for a directional light the same everywhere. CPU shadow tests that should agree
  // with the renderer use the same.
  double ShadowNormalOffset(size_t light, const Vec3d& point) const;
  // Light `i`'s shadow map: texels per side (0 without shadows), its faces (1, or 6 for a
  // cube map: ShadowMapIsCube) and the clip transform each face was rendered with (GL
  // conventions: depth compared in window space [0, 1], GL_LEQUAL, filtered as frame.frag's
  // ShadowVisibility says; the map's depths pushed back by one unit of depth, no slope
  // term). A point's face in a cube map is the one whose clip w (its distance from the light
  // along the face's axis) is largest. For CPU references of the filter. A spot light's cube
  // map draws only the faces that see some of its cone (ShadowMapFacesDrawn of them); the
  // others hold the far depth (lit), where the spot's cone factor is 0 anyway.
  int ShadowMapSize(size_t light) const;
  ShadowFilter shadow_filter() const;  // RendererOptions'
  int ShadowMapFaces(size_t light) const;
  int ShadowMapFacesDrawn(size_t light) const;
  Mat4d ShadowClipFromWorld(size_t light, int face = 0) const;

  // The bare textured render (albedo only), for the benchmark's baseline: drawn as the frame's
  // geometry pass draws (back faces of closed meshes culled where that pass culls them).
  ImageF RenderAlbedo(const PinholeCamera& camera, const Rigid3d& proj_from_world);
  void RenderAlbedo(const PinholeCamera& camera, const Rigid3d& proj_from_world, ImageF* albedo);

 private:
  // Draws the frame pass into the colour texture `target_color` (cleared to 0, k x the
  // camera's resolution): linear values, or drive values encoded with this brightness. The
  // passes draw with their own framebuffers (the view's kept part's, or a geometry buffer
  // kept per size), `target_color` as output 0. With `target_color` 0 (k = 1, encoded), the
  // shading pass writes the drive values into the buffer texture bound to image unit 0
  // instead (cleared to 0, 3 16-bit values per pixel in Image16's layout:
  // RendererOptions::write_frames_to_buffer).
  void DrawLinearFrame(const PinholeCamera& camera, const Rigid3d& proj_from_world, const FrameOptions& options,
                       int k, unsigned target_color, std::optional<double> encode_brightness);
  // The encoding pass reading the linear frame from a GL texture name.
  void EncodeTexture(unsigned source_texture, const PinholeCamera& camera, double brightness,
                     const ProjectorResponse& response, Image16* frame);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shaderlamps
