// The palace (21k triangles) from a projector at 1024x768 and 1920x1080 on this machine's
// OpenGL: the bare textured render (albedo only) against the full frame pass (shading with
// the viewer as shading view, shadow-map lookups, radiance adjustment, blend weights, the
// response encoding), both reading the frame back into an image kept from frame to frame.
// Issue target: the full pass costs at most 1.3x the bare render. The GL device is the
// headless context's (a GPU where there is one; SHADERLAMPS_GL_DEVICE picks), and the bare
// render's label names it.
//
// The full pass as a live show runs it: the tracked viewer moves every frame, so the
// specular lobes are shaded anew each time while the view-independent part is kept
// (RendererOptions::cached_views); frames whose weights or light's intensity change too (the
// part still kept); and, for comparison, every frame shaded from scratch (no kept part), and
// a frame whose theta_max changed (the part shaded anew from the view's kept geometry pass).
// Where a frame shaded from scratch spends its time: the same frames with the light's
// shadows off, with a 1024 x 1024 shadow map instead of 4096 x 4096, and with no lights at
// all (what is left: the geometry pass, radiance adjustment, weights, ambient and the
// encoding). Smaller shadow maps against the width of their shadow edges in projector
// pixels (edge_px). The same ratios with the projector zoomed until the palace fills its
// frame (the ratio grows with the share of the frame the object covers, covered_px), and
// each frame's passes timed (BM_PalacePassTimes). Frames that shade their unlit pixels too
// (RendererOptions::skip_unlit_pixels off: the `_no_skip` variants), for the gain of leaving
// them out in the same run; frames read back through an RGBA16 texture instead of a buffer in
// the frame's layout (RendererOptions::write_frames_to_buffer off: the `_texture` variants).
// Frames with the bilinear shadow filter (RendererOptions::shadow_filter: the
// `_bilinear_shadows` variants, their automatic map sized for it) against the tent's. And the
// coverage pass that blending reads, once per projector (BM_PalaceCoveragePass).
// scripts/bench-render runs the ratios of the target in rounds and prints them as a table.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/pipeline/frames_source.h"
#include "shaderlamps/pipeline/physical_scene.h"
#include "shaderlamps/pipeline/render_job.h"
#include "shaderlamps/render/gl_context.h"
#include "shaderlamps/render/renderer.h"
#include "shaderlamps/scene/project.h"

namespace shaderlamps {
namespace {

double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

// The projector widths every benchmark of the palace runs at (1024x768 and 1920x1080: the
// resolutions PalaceProjectorAt gives), timed in milliseconds.
void PalaceSizes(benchmark::internal::Benchmark* family) { family->Arg(1024)->Arg(1920)->Unit(benchmark::kMillisecond); }

// The palace project's first projector (4:3, 1024x768) at `width` columns: its lens scaled
// (Projector::Resize, the throw ratio fx / width kept), and at 1920 a 16:9 projector's 1080
// rows, the lens shift (cy / height) kept, so the rows cut are those above and below the
// principal point in the same proportion.
Projector PalaceProjectorAt(const Project& project, int width) {
  Projector projector = project.projectors.at(0);
  projector.Resize(width);
  if (width == 1920) {
    const int rows = 1080;
    PinholeCamera& camera = *projector.intrinsics;
    camera.cy *= static_cast<double>(rows) / camera.height;
    camera.height = projector.height = rows;
  }
  return projector;
}

// The renderers the benchmarks compare, each made on first use (a renderer with shadows
// holds a 4096 x 4096 shadow map per light unless said).
enum class Variant {
  kKeptPart,              // the default options: the view-independent part kept per view
  kKeptPartShadowMap2048,  // the same with a 2048 x 2048 shadow map
  kKeptPartShadowMap1024,  // the same with a 1024 x 1024 shadow map
  kFromScratch,           // cached_views = 0: every frame shaded from scratch
  kWithoutShadows,        // from scratch, the light without shadows
  kShadowMap2048,         // from scratch, a 2048 x 2048 shadow map
  kShadowMap1024,         // from scratch, a 1024 x 1024 shadow map
  kWithoutLights,         // from scratch, no lights
  kKeptPartAutomaticMap,    // kept part, the shadow map the render job sizes for the projector
  kFromScratchAutomaticMap,  // from scratch, the same map
  kLampMap2048,          // from scratch, the light a lamp among the objects (a cube map of 2048² faces)
  kKeptPartLampMap2048,  // the same lamp, the kept part
  kSpotLampMap2048,          // from scratch, the lamp a spot light (SpotLamp: one view of its cone, 2048²)
  kKeptPartSpotLampMap2048,  // the same spot, the kept part
  kKeptPartWideSpotLampMap2048,  // the kept part, the lamp a spot of 75 degrees (a cube map, its faces outside the cone not drawn)
  kKeptPartFourLights,  // the kept part, automatic maps, FourLights()
  kTimedBare,                  // RendererOptions::time_passes, for the bare render
  kTimedFromScratchAutomaticMap,  // the same, from scratch, the automatic map
  kTimedKeptPartAutomaticMap,     // the same, the kept part, the automatic map
  kFilledFromScratchAutomaticMap,  // from scratch, the automatic map, the projector zoomed onto the palace (PalaceRig::filled)
  kFilledKeptPartAutomaticMap,     // the same, the kept part
  // RendererOptions::skip_unlit_pixels off: the shading pass runs for every covered pixel.
  kFromScratchAutomaticMapNoSkip,       // from scratch, the automatic map
  kKeptPartAutomaticMapNoSkip,          // the kept part, the automatic map
  kTimedFromScratchAutomaticMapNoSkip,  // from scratch, the automatic map, time_passes
  // RendererOptions::write_frames_to_buffer off: the frame through an RGBA16 texture.
  kFromScratchAutomaticMapTexture,       // from scratch, the automatic map
  kKeptPartAutomaticMapTexture,          // the kept part, the automatic map
  kTimedFromScratchAutomaticMapTexture,  // from scratch, the automatic map, time_passes
  // RendererOptions::shadow_filter ShadowFilter::kBilinear, the automatic map sized for it.
  kFromScratchBilinearShadows,       // from scratch
  kKeptPartBilinearShadows,          // the kept part
  kTimedFromScratchBilinearShadows,  // from scratch, time_passes
  kCount,
};

struct VariantOptions {
  bool kept_part = false;
  int shadow_map_size = RendererOptions().shadow_map_size;  // 0: AutomaticShadowMapSize for the rig's projector
  bool shadows = true, lights = true;
  bool time_passes = false;  // RendererOptions::time_passes
  bool filled = false;       // the projector zoomed so that the palace fills its frame (PalaceRig::filled)
  bool skip_unlit = true;    // RendererOptions::skip_unlit_pixels
  bool to_buffer = true;     // RendererOptions::write_frames_to_buffer
  ShadowFilter shadow_filter = ShadowFilter::kTent;  // RendererOptions'; the automatic map sized for it
  // The palace's light, or in its place Lamp(), SpotLamp() or SpotLamp() widened to 75
  // degrees, or FourLights().
  enum class Light { kPalace, kLamp, kSpotLamp, kWideSpotLamp, kFour } light = Light::kPalace;
};

// A point light among the palace's objects: on the plinth between the hall and the +x edge,
// 6 cm above it, as bright there as the directional light it replaces (a cube shadow map).
VirtualLight Lamp() {
  VirtualLight lamp;
  lamp.type = VirtualLight::Type::kPoint;
  lamp.position = Vec3d(0.24, -0.1, 0.1);
  lamp.intensity = 0.04 * Vec3d(1.0, 0.92, 0.8);
  lamp.shadows = true;
  return lamp;
}

// Lamp() as a spot light aimed at the hall's centre, its cone 45 degrees each side of the
// axis (30 at full intensity): its shadow map one view of its cone (float depth), not six.
VirtualLight SpotLamp() {
  VirtualLight spot = Lamp();
  spot.type = VirtualLight::Type::kSpot;
  spot.direction = (Vec3d(0.0, 0.0, 0.05) - spot.position).normalized();
  spot.inner_cone_deg = 30;
  spot.outer_cone_deg = 45;
  return spot;
}

// The palace's light with three more, all casting shadows: a second directional light from the
// other side, SpotLamp() and a point light above the hall (a cone about the scene).
std::vector<VirtualLight> FourLights(const std::vector<VirtualLight>& palace) {
  std::vector<VirtualLight> lights = palace;
  VirtualLight other = palace.at(0);
  other.direction = Vec3d(0.5, -0.3, -0.8).normalized();
  other.intensity = 0.3 * palace.at(0).intensity;
  lights.push_back(other);
  lights.push_back(SpotLamp());
  VirtualLight above = Lamp();
  above.position = Vec3d(-0.3, 0.4, 1.2);
  above.intensity = 0.3 * Vec3d::Ones();
  lights.push_back(above);
  for (VirtualLight& light : lights) light.shadows = true;
  return lights;
}

VariantOptions OptionsOf(Variant variant) {
  switch (variant) {
    case Variant::kKeptPart: return {.kept_part = true};
    case Variant::kKeptPartShadowMap2048: return {.kept_part = true, .shadow_map_size = 2048};
    case Variant::kKeptPartShadowMap1024: return {.kept_part = true, .shadow_map_size = 1024};
    case Variant::kFromScratch: return {};
    case Variant::kWithoutShadows: return {.shadows = false};
    case Variant::kShadowMap2048: return {.shadow_map_size = 2048};
    case Variant::kShadowMap1024: return {.shadow_map_size = 1024};
    case Variant::kWithoutLights: return {.lights = false};
    case Variant::kKeptPartAutomaticMap: return {.kept_part = true, .shadow_map_size = 0};
    case Variant::kFromScratchAutomaticMap: return {.shadow_map_size = 0};
    case Variant::kLampMap2048: return {.shadow_map_size = 2048, .light = VariantOptions::Light::kLamp};
    case Variant::kKeptPartLampMap2048:
      return {.kept_part = true, .shadow_map_size = 2048, .light = VariantOptions::Light::kLamp};
    case Variant::kSpotLampMap2048: return {.shadow_map_size = 2048, .light = VariantOptions::Light::kSpotLamp};
    case Variant::kKeptPartSpotLampMap2048:
      return {.kept_part = true, .shadow_map_size = 2048, .light = VariantOptions::Light::kSpotLamp};
    case Variant::kKeptPartWideSpotLampMap2048:
      return {.kept_part = true, .shadow_map_size = 2048, .light = VariantOptions::Light::kWideSpotLamp};
    case Variant::kKeptPartFourLights: return {.kept_part = true, .shadow_map_size = 0, .light = VariantOptions::Light::kFour};
    case Variant::kTimedBare: return {.kept_part = true, .time_passes = true};
    case Variant::kTimedFromScratchAutomaticMap: return {.shadow_map_size = 0, .time_passes = true};
    case Variant::kTimedKeptPartAutomaticMap: return {.kept_part = true, .shadow_map_size = 0, .time_passes = true};
    case Variant::kFilledFromScratchAutomaticMap: return {.shadow_map_size = 0, .filled = true};
    case Variant::kFilledKeptPartAutomaticMap: return {.kept_part = true, .shadow_map_size = 0, .filled = true};
    case Variant::kFromScratchAutomaticMapNoSkip: return {.shadow_map_size = 0, .skip_unlit = false};
    case Variant::kKeptPartAutomaticMapNoSkip: return {.kept_part = true, .shadow_map_size = 0, .skip_unlit = false};
    case Variant::kTimedFromScratchAutomaticMapNoSkip:
      return {.shadow_map_size = 0, .time_passes = true, .skip_unlit = false};
    case Variant::kFromScratchAutomaticMapTexture: return {.shadow_map_size = 0, .to_buffer = false};
    case Variant::kKeptPartAutomaticMapTexture: return {.kept_part = true, .shadow_map_size = 0, .to_buffer = false};
    case Variant::kTimedFromScratchAutomaticMapTexture:
      return {.shadow_map_size = 0, .time_passes = true, .to_buffer = false};
    case Variant::kFromScratchBilinearShadows: return {.shadow_map_size = 0, .shadow_filter = ShadowFilter::kBilinear};
    case Variant::kKeptPartBilinearShadows:
      return {.kept_part = true, .shadow_map_size = 0, .shadow_filter = ShadowFilter::kBilinear};
    case Variant::kTimedFromScratchBilinearShadows:
      return {.shadow_map_size = 0, .time_passes = true, .shadow_filter = ShadowFilter::kBilinear};
    case Variant::kCount: break;
  }
  return {};
}

struct PalaceRig {
  HeadlessGlContext context;
  Project project;
  std::vector<TriangleMesh> meshes;
  ResolvedAppearance appearance;
  std::unique_ptr<ProjectorRenderer> renderers[static_cast<int>(Variant::kCount)];
  Rigid3d pose;
  ImageF weights;
  // A view of the palace from the rig's projector pose, and its figures.
  struct View {
    PinholeCamera camera;
    double pixel_on_scene = 0;   // the median size of a projector pixel on the palace, metres
    int covered_pixels = 0;      // the pixels that see the palace (the coverage pass's hits)
    Eigen::AlignedBox2d covered_rect;  // their bounding rectangle in the frame (pixel edges)
    int automatic_map_size = 0;           // pipeline's AutomaticShadowMapSize for the view
    int automatic_bilinear_map_size = 0;  // the same for ShadowFilter::kBilinear
  };
  // The project's first projector at the benchmark's width; and the same (pose, resolution)
  // zoomed, its principal point moved, until the palace's bounding rectangle fills the frame:
  // the bare render's work over the whole frame then weighs less against the shading pass's
  // over the covered pixels.
  View framed, filled;

  const View& ViewOf(Variant variant) const { return OptionsOf(variant).filled ? filled : framed; }

  // The palace's lights, or the variant's lamp or spot in their place (shadows as the palace's).
  std::vector<VirtualLight> LightsOf(Variant variant) const {
    switch (OptionsOf(variant).light) {
      case VariantOptions::Light::kPalace: break;
      case VariantOptions::Light::kLamp: return {Lamp()};
      case VariantOptions::Light::kSpotLamp: return {SpotLamp()};
      case VariantOptions::Light::kWideSpotLamp: {
        VirtualLight wide = SpotLamp();
        wide.inner_cone_deg = 60;
        wide.outer_cone_deg = 75;
        return {wide};
      }
      case VariantOptions::Light::kFour: return FourLights(appearance.lights);
    }
    return appearance.lights;
  }

  ProjectorRenderer& Renderer(Variant variant) {
    std::unique_ptr<ProjectorRenderer>& renderer = renderers[static_cast<int>(variant)];
    if (renderer) return *renderer;
    const VariantOptions variant_options = OptionsOf(variant);
    ResolvedAppearance variant_appearance = appearance;
    RendererOptions options;
    if (!variant_options.kept_part) options.cached_views = 0;
    options.time_passes = variant_options.time_passes;
    options.skip_unlit_pixels = variant_options.skip_unlit;
    options.write_frames_to_buffer = variant_options.to_buffer;
    options.shadow_filter = variant_options.shadow_filter;
    options.shadow_map_size = MapSizeOf(variant);
    variant_appearance.lights = LightsOf(variant);
    for (VirtualLight& light : variant_appearance.lights) light.shadows = variant_options.shadows;
    if (!variant_options.lights) variant_appearance.lights.clear();
    renderer = std::make_unique<ProjectorRenderer>(meshes, std::vector<double>{0.8}, variant_appearance, options);
    return *renderer;
  }

  // `variant`'s shadow map size: its own, or the automatic one for its view and filter.
  int MapSizeOf(Variant variant) const {
    const VariantOptions variant_options = OptionsOf(variant);
    if (variant_options.shadow_map_size > 0) return variant_options.shadow_map_size;
    return variant_options.shadow_filter == ShadowFilter::kTent ? ViewOf(variant).automatic_map_size
                                                                : ViewOf(variant).automatic_bilinear_map_size;
  }

  // The width of a filtered shadow edge of `variant`'s map (the narrowest: ShadowEdgeWidth)
  // in projector pixels on the palace (its one light).
  double ShadowEdgePixels(Variant variant) const {
    Box3d bounds;
    for (const TriangleMesh& mesh : meshes) bounds.extend(mesh.Bounds());
    const VirtualLight light = LightsOf(variant).at(0);
    return ShadowEdgeWidth(bounds, light, MapSizeOf(variant), OptionsOf(variant).shadow_filter) / ViewOf(variant).pixel_on_scene;
  }
};

PalaceRig& Rig(int width) {
  static std::unique_ptr<PalaceRig> rig;
  static int current = 0;
  if (!rig) {
    rig = std::make_unique<PalaceRig>();
    rig->project = ReadProject(SL_SOURCE_DIR "/examples/palace_3proj.json");
    rig->meshes.push_back(MakePalace());
    rig->appearance = ResolveAppearance(rig->project, {rig->meshes[0].material_names});
  }
  if (current != width) {
    const Projector projector = PalaceProjectorAt(rig->project, width);
    rig->pose = *projector.proj_from_world;
    rig->weights = ImageF(projector.intrinsics->width, projector.intrinsics->height, 1, 0.5f);
    const auto measure = [&](const PinholeCamera& camera) {
      PalaceRig::View view;
      view.camera = camera;
      const Coverage coverage = rig->Renderer(Variant::kKeptPart).RenderCoverage(camera, rig->pose, 60.0);
      std::vector<double> depths;
      for (int y = 0; y < camera.height; ++y) {
        for (int x = 0; x < camera.width; ++x) {
          const float depth = coverage.depth[static_cast<size_t>(y) * camera.width + x];
          if (!std::isfinite(depth)) continue;
          depths.push_back(depth);
          view.covered_rect.extend(Eigen::Vector2d(x, y));
          view.covered_rect.extend(Eigen::Vector2d(x + 1, y + 1));
        }
      }
      view.covered_pixels = static_cast<int>(depths.size());
      std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
      view.pixel_on_scene = depths[depths.size() / 2] / camera.fx;
      Project one_projector = rig->project;
      one_projector.projectors = {projector};
      one_projector.projectors[0].intrinsics = camera;
      const PhysicalScene scene = BuildPhysicalScene(one_projector);
      view.automatic_map_size = AutomaticShadowMapSize(scene, rig->appearance.lights, {camera}, {rig->pose});
      view.automatic_bilinear_map_size =
          AutomaticShadowMapSize(scene, rig->appearance.lights, {camera}, {rig->pose}, ShadowFilter::kBilinear);
      return view;
    };
    rig->framed = measure(*projector.intrinsics);
    // Zoomed about the rectangle's centre until its longer side (relative to the frame's) meets
    // the frame's edges, 2 % short of them.
    const PalaceRig::View& framed = rig->framed;
    PinholeCamera zoomed = framed.camera;
    const Eigen::Vector2d centre = framed.covered_rect.center(), sizes = framed.covered_rect.sizes();
    const double zoom = 0.98 * std::min(zoomed.width / sizes.x(), zoomed.height / sizes.y());
    zoomed.fx *= zoom;
    zoomed.fy *= zoom;
    zoomed.skew *= zoom;
    zoomed.cx = 0.5 * zoomed.width - zoom * (centre.x() - framed.camera.cx);
    zoomed.cy = 0.5 * zoomed.height - zoom * (centre.y() - framed.camera.cy);
    rig->filled = measure(zoomed);
    // The renderers with the automatic shadow map, made again with this width's size.
    for (int variant = 0; variant < static_cast<int>(Variant::kCount); ++variant) {
      if (OptionsOf(static_cast<Variant>(variant)).shadow_map_size == 0) rig->renderers[variant].reset();
    }
    current = width;
  }
  return *rig;
}

// The viewer of frame i: the project's first viewer moved along a 10 cm circle, a new
// position every frame.
Vec3d MovingViewer(const PalaceRig& rig, int64_t i) {
  const double angle = 0.1 * static_cast<double>(i);
  return rig.project.viewers[0].position + 0.1 * Vec3d(std::cos(angle), std::sin(angle), 0.0);
}

// The first viewer as the shading view, the projector's response, the rig's weights.
FrameOptions FrameOptionsFor(const PalaceRig& rig) {
  FrameOptions options;
  options.viewer_position = rig.project.viewers[0].position;
  options.response = rig.project.projectors[0].response;
  options.weights = &rig.weights;
  return options;
}

void BM_PalaceBareTexturedRender(benchmark::State& state) {
  PalaceRig& rig = Rig(static_cast<int>(state.range(0)));
  ImageF albedo;
  rig.Renderer(Variant::kKeptPart).RenderAlbedo(rig.framed.camera, rig.pose, &albedo);  // warm-up: shaders compiled, targets made
  for (auto _ : state) {
    rig.Renderer(Variant::kKeptPart).RenderAlbedo(rig.framed.camera, rig.pose, &albedo);
    benchmark::DoNotOptimize(albedo.data());
  }
  state.counters["fps"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(rig.context.Description());  // the device every figure of the run comes from
}
BENCHMARK(BM_PalaceBareTexturedRender)->Apply(PalaceSizes)->UseRealTime()->ComputeStatistics("min", Min);

// The coverage pass (what blending/ reads: per pixel the surface point, normal, depth, ids, lit
// flag), its four targets read back into a Coverage, as the render and evaluate jobs draw it
// once per projector.
void BM_PalaceCoveragePass(benchmark::State& state) {
  PalaceRig& rig = Rig(static_cast<int>(state.range(0)));
  ProjectorRenderer& renderer = rig.Renderer(Variant::kKeptPart);
  benchmark::DoNotOptimize(renderer.RenderCoverage(rig.framed.camera, rig.pose, 60.0));  // warm-up
  for (auto _ : state) benchmark::DoNotOptimize(renderer.RenderCoverage(rig.framed.camera, rig.pose, 60.0));
}
BENCHMARK(BM_PalaceCoveragePass)->Apply(PalaceSizes)->UseRealTime()->ComputeStatistics("min", Min);

// Encoded frames of `renderer` with the viewer moving every frame (after one warm-up frame).
void MovingViewerFrames(benchmark::State& state, const PalaceRig& rig, ProjectorRenderer& renderer) {
  FrameOptions options = FrameOptionsFor(rig);
  int64_t frame = 0;
  Image16 drive;
  renderer.RenderEncodedFrame(rig.framed.camera, rig.pose, options, 2.0, &drive);
  for (auto _ : state) {
    options.viewer_position = MovingViewer(rig, ++frame);
    renderer.RenderEncodedFrame(rig.framed.camera, rig.pose, options, 2.0, &drive);
    benchmark::DoNotOptimize(drive.data());
  }
  state.counters["fps"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_PalaceFullFramePass(benchmark::State& state) {
  PalaceRig& rig = Rig(static_cast<int>(state.range(0)));
  MovingViewerFrames(state, rig, rig.Renderer(Variant::kKeptPart));
}
BENCHMARK(BM_PalaceFullFramePass)->Apply(PalaceSizes)->UseRealTime()->ComputeStatistics("min", Min);

void BM_PalaceFullFramePassWithoutKeptPart(benchmark::State& state) {
  PalaceRig& rig = Rig(static_cast<int>(state.range(0)));
  MovingViewerFrames(state, rig, rig.Renderer(Variant::kFromScratch));
}
BENCHMARK(BM_PalaceFullFramePassWithoutKeptPart)->Apply(PalaceSizes)->UseRealTime()->ComputeStatistics("min", Min);

// Frames shaded from scratch by one of the rig's variant renderers (the viewer moving).
void BM_PalaceFromScratch(benchmark::State& state, Variant variant) {
  PalaceRig& rig = Rig(static_cast<int>(state.range(0)));
  MovingViewerFrames(state, rig, rig.Renderer(variant));
}
BENCHMARK_CAPTURE(BM_PalaceFromScratch, without_shadows, Variant::kWithoutShadows)
    ->Apply(PalaceSizes)->UseRealTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceFromScratch, shadow_map_1024, Variant::kShadowMap1024)
    ->Apply(PalaceSizes)->UseRealTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceFromScratch, without_lights, Variant::kWithoutLights)
    ->Apply(PalaceSizes)->UseRealTime()->ComputeStatistics("min", Min);

// The ratio measured within one loop: each iteration draws a bare frame and a full
// frame (viewer moving) one after the other, so that both see the same phase of a machine
// whose speed drifts (this VM's does, by 10-30 % over seconds). The iteration time is the
// full frame's; counters: bare_ms, and ratio = the sum of full frames' times over the sum
// of bare frames'. Besides the viewer, the weights may change every frame (a re-blend, as
// BM_PalaceFullFramePassNewWeights: the part kept, the weights uploaded again), the light may
// move (SetLights: its shadow map drawn again, the kept part shaded anew) or dim (SetLights:
// the part kept), or theta_max may change (59.9 and 60 degrees in turn: the part shaded anew
// from the kept geometry pass, no shadow map drawn); or, of several lights, the first alone
// may move (its shadow map drawn again, its S alone shaded anew).
enum class Change { kViewer, kWeights, kLight, kLightIntensity, kThetaMax, kFirstLight };

// `lights` turned by 0.01 rad per frame about the palace's vertical axis (a directional
// light's direction, a point light's position), back where they started every 50 frames.
std::vector<VirtualLight> TurnedLights(std::vector<VirtualLight> lights, int64_t frame) {
  const Eigen::AngleAxisd turn(0.01 * static_cast<double>(frame % 50), Vec3d::UnitZ());
  for (VirtualLight& light : lights) {
    light.direction = turn * light.direction;
    light.position = turn * light.position;
  }
  return lights;
}

// The palace's light dimmed by 1 % of its intensity per frame, back to full every 50 frames.
std::vector<VirtualLight> DimmedLights(const PalaceRig& rig, int64_t frame) {
  std::vector<VirtualLight> lights = rig.appearance.lights;
  for (VirtualLight& light : lights) light.intensity *= 1.0 - 0.01 * static_cast<double>(frame % 50);
  return lights;
}

// The wall times of frames drawn in pairs from the rig's projector pose through `camera`: in
// each iteration of `state` a bare frame by `bare`, then a full frame by `full` with the viewer
// moving (after `before_full(frame)`, which may change its weights or lights), then
// `after_pair()`; the iteration time is the full frame's.
struct PairedFrames {
  double bare_s = 0, full_s = 0;  // the sums of the bare and of the full frames' times
  int64_t frames = 0;
  double PerFrame(double sum) const { return sum / static_cast<double>(std::max<int64_t>(frames, 1)); }
};
template <typename BeforeFull, typename AfterPair>
PairedFrames DrawPairedFrames(benchmark::State& state, const PalaceRig& rig, const PinholeCamera& camera,
                              ProjectorRenderer& bare, ProjectorRenderer& full, FrameOptions& options,
                              BeforeFull before_full, AfterPair after_pair) {
  ImageF albedo;
  Image16 drive;
  bare.RenderAlbedo(camera, rig.pose, &albedo);  // warm-up: shaders compiled, targets made
  // Two full frames changed as the loop's are (frames 1 and 2), so that the program variants
  // its frames use (a kept part's with stale lights, say) are compiled before the clock runs;
  // the loop's first frame, 1 again, then differs from the last of these as every later frame
  // does from the one before.
  for (const int64_t frame : {1, 2}) {
    options.viewer_position = MovingViewer(rig, frame);
    before_full(frame);
    full.RenderEncodedFrame(camera, rig.pose, options, 2.0, &drive);
  }
  using Clock = std::chrono::steady_clock;
  PairedFrames times;
  for (auto _ : state) {
    const Clock::time_point start = Clock::now();
    bare.RenderAlbedo(camera, rig.pose, &albedo);
    benchmark::DoNotOptimize(albedo.data());
    const Clock::time_point middle = Clock::now();
    options.viewer_position = MovingViewer(rig, ++times.frames);
    before_full(times.frames);
    full.RenderEncodedFrame(camera, rig.pose, options, 2.0, &drive);
    benchmark::DoNotOptimize(drive.data());
    const Clock::time_point end = Clock::now();
    const double full_frame_s = std::chrono::duration<double>(end - middle).count();
    times.bare_s += std::chrono::duration<double>(middle - start).count();
    times.full_s += full_frame_s;
    state.SetIterationTime(full_frame_s);
    after_pair();
  }
  return times;
}

void BM_PalaceRatioToBare(benchmark::State& state, Variant variant, Change change) {
  PalaceRig& rig = Rig(static_cast<int>(state.range(0)));
  ProjectorRenderer& full = rig.Renderer(variant);
  ProjectorRenderer& bare = rig.Renderer(Variant::kKeptPart);  // as BM_PalaceBareTexturedRender's
  const std::vector<VirtualLight> lights = rig.LightsOf(variant);
  FrameOptions options = FrameOptionsFor(rig);
  ImageF weights = rig.weights;
  options.weights = &weights;
  const auto before_full = [&](int64_t frame) {
    if (change == Change::kWeights) weights.at(0, 0) = static_cast<float>(frame % 2);
    if (change == Change::kLight) full.SetLights(TurnedLights(lights, frame));
    if (change == Change::kFirstLight) {
      std::vector<VirtualLight> first_turned = lights;
      first_turned[0] = TurnedLights({lights[0]}, frame)[0];
      full.SetLights(first_turned);
    }
    if (change == Change::kLightIntensity) full.SetLights(DimmedLights(rig, frame));
    if (change == Change::kThetaMax) options.theta_max_deg = frame % 2 == 0 ? 60.0 : 59.9;
  };
  const PairedFrames times = DrawPairedFrames(state, rig, rig.ViewOf(variant).camera, bare, full, options, before_full, [] {});
  state.counters["bare_ms"] = 1e3 * times.PerFrame(times.bare_s);
  state.counters["ratio"] = times.bare_s > 0 ? times.full_s / times.bare_s : 0.0;
  if (change == Change::kLight || change == Change::kLightIntensity || change == Change::kFirstLight) {
    full.SetLights(lights);  // as the other benchmarks expect
  }
  if (OptionsOf(variant).shadows && OptionsOf(variant).lights) {
    state.counters["edge_px"] = rig.ShadowEdgePixels(variant);
    state.counters["faces_drawn"] = full.ShadowMapFacesDrawn(0);
  }
  if (OptionsOf(variant).shadow_map_size == 0) state.counters["map_size"] = rig.MapSizeOf(variant);
  state.counters["covered_px"] = rig.ViewOf(variant).covered_pixels;
}
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part, Variant::kKeptPart, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_new_weights, Variant::kKeptPart, Change::kWeights)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_moving_light, Variant::kKeptPart, Change::kLight)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_dimming_light, Variant::kKeptPart, Change::kLightIntensity)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_new_theta_max, Variant::kKeptPart, Change::kThetaMax)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, from_scratch, Variant::kFromScratch, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
// What a smaller shadow map (RendererOptions::shadow_map_size, a project's
// render.shadow_map_size) saves where it is drawn or read, against its wider edges (edge_px).
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_moving_light_map_2048, Variant::kKeptPartShadowMap2048, Change::kLight)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_moving_light_map_1024, Variant::kKeptPartShadowMap1024, Change::kLight)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
// The shadow map the render and evaluate jobs choose (render.shadow_map_size "auto").
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_automatic_map, Variant::kKeptPartAutomaticMap, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_moving_light_automatic_map, Variant::kKeptPartAutomaticMap, Change::kLight)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, from_scratch_automatic_map, Variant::kFromScratchAutomaticMap, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
// The same two without the stencil test that leaves the unlit pixels out of the shading pass
// (RendererOptions::skip_unlit_pixels; where the GL has no GL_ARB_shader_stencil_export, they
// are the frames above).
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_automatic_map_no_skip, Variant::kKeptPartAutomaticMapNoSkip,
                  Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, from_scratch_automatic_map_no_skip, Variant::kFromScratchAutomaticMapNoSkip,
                  Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
// The same two read back through an RGBA16 texture (cleared, read back, repacked into rgb)
// instead of a buffer in the frame's layout (RendererOptions::write_frames_to_buffer).
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_automatic_map_texture, Variant::kKeptPartAutomaticMapTexture,
                  Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, from_scratch_automatic_map_texture, Variant::kFromScratchAutomaticMapTexture,
                  Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
// The bilinear shadow filter (one lookup per pixel, not the tent's four; the automatic map
// sized for its edges, half as many texels per side): from scratch, kept, and with the light
// turning every frame (its map drawn anew).
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, from_scratch_bilinear_shadows, Variant::kFromScratchBilinearShadows, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_bilinear_shadows, Variant::kKeptPartBilinearShadows, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_moving_light_bilinear_shadows, Variant::kKeptPartBilinearShadows,
                  Change::kLight)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
// The projector zoomed onto the palace (PalaceRig::filled): how the ratios depend on how much
// of the frame the object covers (covered_px).
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, filled_from_scratch_automatic_map, Variant::kFilledFromScratchAutomaticMap,
                  Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, filled_kept_part_automatic_map, Variant::kFilledKeptPartAutomaticMap, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, from_scratch_map_2048, Variant::kShadowMap2048, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, from_scratch_map_1024, Variant::kShadowMap1024, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
// A lamp among the objects: its cube map's six faces drawn where it moves, one face read per
// pixel (beside from_scratch_map_2048 and kept_part_moving_light_map_2048).
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, from_scratch_lamp_map_2048, Variant::kLampMap2048, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_moving_lamp_map_2048, Variant::kKeptPartLampMap2048, Change::kLight)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
// The lamp as a spot light: one view of its cone drawn where it moves.
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, from_scratch_spot_lamp_map_2048, Variant::kSpotLampMap2048, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_moving_spot_lamp_map_2048, Variant::kKeptPartSpotLampMap2048, Change::kLight)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
// The spot widened past 60 degrees: a cube map, the faces that see none of its cone cleared only.
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_moving_wide_spot_lamp_map_2048, Variant::kKeptPartWideSpotLampMap2048,
                  Change::kLight)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);

// Four lights with shadows (FourLights), the viewer moving, then the first light alone moving
// as well.
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_four_lights, Variant::kKeptPartFourLights, Change::kViewer)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);
BENCHMARK_CAPTURE(BM_PalaceRatioToBare, kept_part_four_lights_one_moving, Variant::kKeptPartFourLights, Change::kFirstLight)
    ->Apply(PalaceSizes)->UseManualTime()->ComputeStatistics("min", Min);

// Where the time of BM_PalaceRatioToBare's frames goes, pass by pass (RendererOptions::
// time_passes: the GL finishes the work before each pass and the pass before its clock
// stops, which slows every frame by the waits, so the ratios stay BM_PalaceRatioToBare's).
// Each iteration draws a bare frame and a full frame (viewer moving), the iteration time the
// full frame's; counters, per frame in ms: the bare render's wall time (bare_ms), its one
// pass (bare_draw_ms) and the clearing of its target (bare_clear_ms), the full frame's wall
// time (frame_ms), its geometry pass (geometry_ms, 0 for a kept part's frame), shading pass
// (shading_ms) and the clearing of its output (clear_ms); what is left of each (the rest:
// the read back and the copy into the frame, the waits) as bare_rest_ms and frame_rest_ms;
// the pixels that see the palace (covered_px) and those of them the shading pass shades
// (shaded_px: without the ones the stencil test leaves out as unlit,
// RendererOptions::skip_unlit_pixels).
void BM_PalacePassTimes(benchmark::State& state, Variant variant) {
  PalaceRig& rig = Rig(static_cast<int>(state.range(0)));
  ProjectorRenderer& full = rig.Renderer(variant);
  ProjectorRenderer& bare = rig.Renderer(Variant::kTimedBare);
  FrameOptions options = FrameOptionsFor(rig);
  double bare_draw_ms = 0, bare_clear_ms = 0, geometry_ms = 0, shading_ms = 0, clear_ms = 0;
  int64_t shaded_pixels = 0;
  const PairedFrames times = DrawPairedFrames(state, rig, rig.ViewOf(variant).camera, bare, full, options, [](int64_t) {}, [&] {
    bare_draw_ms += bare.LastPassTimes().geometry_ms;
    bare_clear_ms += bare.LastPassTimes().clear_ms;
    const PassTimes passes = full.LastPassTimes();
    geometry_ms += passes.geometry_ms;
    shading_ms += passes.shading_ms;
    clear_ms += passes.clear_ms;
    shaded_pixels = passes.shaded_pixels;
  });
  state.counters["bare_ms"] = 1e3 * times.PerFrame(times.bare_s);
  state.counters["bare_draw_ms"] = times.PerFrame(bare_draw_ms);
  state.counters["bare_clear_ms"] = times.PerFrame(bare_clear_ms);
  state.counters["bare_rest_ms"] = times.PerFrame(1e3 * times.bare_s - bare_draw_ms - bare_clear_ms);
  state.counters["frame_ms"] = 1e3 * times.PerFrame(times.full_s);
  state.counters["geometry_ms"] = times.PerFrame(geometry_ms);
  state.counters["shading_ms"] = times.PerFrame(shading_ms);
  state.counters["clear_ms"] = times.PerFrame(clear_ms);
  state.counters["frame_rest_ms"] = times.PerFrame(1e3 * times.full_s - geometry_ms - shading_ms - clear_ms);
  state.counters["covered_px"] = rig.ViewOf(variant).covered_pixels;
  state.counters["shaded_px"] = static_cast<double>(shaded_pixels);
}
BENCHMARK_CAPTURE(BM_PalacePassTimes, from_scratch_automatic_map, Variant::kTimedFromScratchAutomaticMap)
    ->Apply(PalaceSizes)->UseManualTime();
BENCHMARK_CAPTURE(BM_PalacePassTimes, from_scratch_automatic_map_no_skip, Variant::kTimedFromScratchAutomaticMapNoSkip)
    ->Apply(PalaceSizes)->UseManualTime();
BENCHMARK_CAPTURE(BM_PalacePassTimes, from_scratch_automatic_map_texture, Variant::kTimedFromScratchAutomaticMapTexture)
    ->Apply(PalaceSizes)->UseManualTime();
BENCHMARK_CAPTURE(BM_PalacePassTimes, kept_part_automatic_map, Variant::kTimedKeptPartAutomaticMap)
    ->Apply(PalaceSizes)->UseManualTime();
BENCHMARK_CAPTURE(BM_PalacePassTimes, from_scratch_bilinear_shadows, Variant::kTimedFromScratchBilinearShadows)
    ->Apply(PalaceSizes)->UseManualTime();

// Weights that change every frame (a re-blend): the view's kept part holds, the weights are
// uploaded again.
void BM_PalaceFullFramePassNewWeights(benchmark::State& state) {
  PalaceRig& rig = Rig(static_cast<int>(state.range(0)));
  FrameOptions options = FrameOptionsFor(rig);
  ImageF weights = rig.weights;
  options.weights = &weights;
  int64_t frame = 0;
  Image16 drive;
  for (auto _ : state) {
    weights.at(0, 0) = static_cast<float>(++frame % 2);
    options.viewer_position = MovingViewer(rig, frame);
    rig.Renderer(Variant::kKeptPart).RenderEncodedFrame(rig.framed.camera, rig.pose, options, 2.0, &drive);
    benchmark::DoNotOptimize(drive.data());
  }
  state.counters["fps"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PalaceFullFramePassNewWeights)->Apply(PalaceSizes)->UseRealTime()->ComputeStatistics("min", Min);

// A first frame as `shaderlamps render` draws it (shaded from scratch, the global brightness
// computed on the CPU from the read-back linear frame: upload, encode, read back again).
void BM_PalaceFullFramePassTwoStep(benchmark::State& state) {
  PalaceRig& rig = Rig(static_cast<int>(state.range(0)));
  FrameOptions options = FrameOptionsFor(rig);
  int64_t frame = 0;
  for (auto _ : state) {
    options.viewer_position = MovingViewer(rig, ++frame);
    const ImageF linear = rig.Renderer(Variant::kFromScratch).RenderLinearFrame(rig.framed.camera, rig.pose, options);
    benchmark::DoNotOptimize(rig.Renderer(Variant::kFromScratch).EncodeFrame(linear, rig.framed.camera, 2.0, options.response));
  }
  state.counters["fps"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PalaceFullFramePassTwoStep)->Apply(PalaceSizes)->UseRealTime()->ComputeStatistics("min", Min);

// The full pass with the kept part, linear values read back as float (no encoding).
void BM_PalaceFramePassWithoutEncoding(benchmark::State& state) {
  PalaceRig& rig = Rig(static_cast<int>(state.range(0)));
  FrameOptions options = FrameOptionsFor(rig);
  int64_t frame = 0;
  for (auto _ : state) {
    options.viewer_position = MovingViewer(rig, ++frame);
    benchmark::DoNotOptimize(rig.Renderer(Variant::kKeptPart).RenderLinearFrame(rig.framed.camera, rig.pose, options));
  }
  state.counters["fps"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PalaceFramePassWithoutEncoding)->Apply(PalaceSizes)->UseRealTime()->ComputeStatistics("min", Min);

// What render.json records of the frames' source (pipeline/frames_source.h), computed by
// `render` once and by `simulate` once: the palace project (3 projectors at 1024x768, 21k
// triangles, 256² built-in textures), and the same with one material's texture 4096 x 4096
// (its 50M floats of texels hashed too).
void BM_PalaceFramesSource(benchmark::State& state) {
  const Project project = ReadProject(SL_SOURCE_DIR "/examples/palace_3proj.json");
  const PhysicalScene scene = BuildPhysicalScene(project);
  ResolvedAppearance appearance = ResolveSceneAppearance(project, scene);
  if (state.range(0) > 0) {
    appearance.materials.at(0).at(0).texture = std::make_shared<ImageF>(state.range(0), state.range(0), 3, 0.5f);
  }
  for (auto _ : state) benchmark::DoNotOptimize(FramesSource(project, scene, appearance));
}
BENCHMARK(BM_PalaceFramesSource)->ArgName("texture")->Arg(0)->Arg(4096)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace shaderlamps
