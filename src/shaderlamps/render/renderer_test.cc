#include "shaderlamps/render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "shaderlamps/blending/coverage.h"
#include "shaderlamps/core/check.h"
#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/geometry/mesh_repair.h"
#include "shaderlamps/render/gl.h"
#include "shaderlamps/render/gl_context.h"
#include "shaderlamps/render/gl_context_testing.h"
#include "shaderlamps/render/gl_objects.h"
#include "shaderlamps/render/shader.h"
#include "shaderlamps/shading/shading.h"

namespace shaderlamps {
namespace {

HeadlessGlContext& Context() { return TestGlContext(); }

struct TestScene {
  Project project;
  std::vector<TriangleMesh> meshes;
  std::vector<double> reflectance;
  ResolvedAppearance appearance;
  RayCaster caster;
  PinholeCamera camera;
  Rigid3d proj_from_world;
};

// An example project with its first projector reduced to 160 x 120.
std::unique_ptr<TestScene> LoadScene(const std::string& example) {
  auto scene = std::make_unique<TestScene>();
  scene->project = ReadProject(std::string(SL_SOURCE_DIR) + "/examples/" + example);
  std::vector<std::vector<std::string>> groups;
  for (const PhysicalObject& object : scene->project.objects) {
    TriangleMesh mesh = *MakeBuiltinObject(object.builtin);
    mesh.Transform(object.world_from_object);
    groups.push_back(mesh.material_names);
    scene->caster.AddMesh(mesh);
    scene->meshes.push_back(std::move(mesh));
    scene->reflectance.push_back(object.reflectance);
  }
  scene->caster.Commit();
  scene->appearance = ResolveAppearance(scene->project, groups, 64);
  Projector& p = scene->project.projectors[0];
  p.Resize(160);
  scene->camera = *p.intrinsics;
  scene->proj_from_world = *p.proj_from_world;
  return scene;
}

// `whole`'s triangles of material group `group`, as a mesh with that one group.
TriangleMesh GroupOf(const TriangleMesh& whole, size_t group) {
  TriangleMesh part = whole;
  part.triangles.clear();
  part.material_ids.clear();
  part.material_names = {whole.material_names.at(group)};
  for (size_t t = 0; t < whole.triangles.size(); ++t) {
    if (whole.material_ids[t] != static_cast<int>(group)) continue;
    part.triangles.push_back(whole.triangles[t]);
    part.material_ids.push_back(0);
  }
  return part;
}

// The scene with each material group of its one object as an object of its own, with the
// given reflectances (one per group): several meshes, each with its own materials, some with
// specular reflection and some without. The first object also lists `unused_groups` groups
// that none of its triangles has, so that the later objects' materials come after them in
// the renderer's material table.
std::unique_ptr<TestScene> SplitByMaterial(std::unique_ptr<TestScene> scene, const std::vector<double>& reflectance,
                                           int unused_groups = 0) {
  SL_CHECK_EQ(scene->meshes.size(), 1u);
  const TriangleMesh whole = scene->meshes[0];
  SL_CHECK_EQ(whole.material_names.size(), reflectance.size());
  scene->meshes.clear();
  std::vector<std::vector<std::string>> groups;
  for (size_t g = 0; g < whole.material_names.size(); ++g) {
    TriangleMesh part = GroupOf(whole, g);
    if (g == 0) {
      for (int u = 0; u < unused_groups; ++u) part.material_names.push_back(fmt::format("unused {}", u));
    }
    groups.push_back(part.material_names);
    scene->meshes.push_back(std::move(part));
  }
  scene->reflectance = reflectance;
  scene->appearance = ResolveAppearance(scene->project, groups, 64);
  return scene;
}

// wall_occluder's triangles of one material group ("plaster": the wall, "checker": the box).
TriangleMesh WallOccluderPart(const std::string& group) {
  const TriangleMesh whole = *MakeBuiltinObject("wall_occluder");
  const auto found = std::find(whole.material_names.begin(), whole.material_names.end(), group);
  SL_CHECK(found != whole.material_names.end());
  return GroupOf(whole, static_cast<size_t>(found - whole.material_names.begin()));
}

// A floor (the wall of wall_occluder laid flat: 1 m x 0.7 m, its top at z = 0, centred on the
// origin) with `objects` on or above it, seen by a 160 x 120 projector (`camera`, `pose`).
std::unique_ptr<TestScene> FloorScene(std::vector<TriangleMesh> objects, const PinholeCamera& camera,
                                      const Rigid3d& pose) {
  auto scene = std::make_unique<TestScene>();
  scene->project = ReadProject(std::string(SL_SOURCE_DIR) + "/examples/wall_occluder_2proj.json");
  TriangleMesh floor = WallOccluderPart("plaster");
  // x stays; y, z -> z, -y (the wall's front, y = 0, becomes the top), then centred on y.
  Mat3d lay_flat;
  lay_flat << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  floor.Transform(Rigid3d(lay_flat, Vec3d(0, -0.35, 0)));
  scene->meshes.push_back(std::move(floor));
  for (TriangleMesh& object : objects) scene->meshes.push_back(std::move(object));
  std::vector<std::vector<std::string>> groups;
  for (const TriangleMesh& mesh : scene->meshes) {
    scene->caster.AddMesh(mesh);
    groups.push_back(mesh.material_names);
    scene->reflectance.push_back(0.8);
  }
  scene->caster.Commit();
  scene->appearance = ResolveAppearance(scene->project, groups, 64);
  scene->camera = camera;
  scene->proj_from_world = pose;
  return scene;
}

PinholeCamera SmallCamera(double focal) {
  PinholeCamera camera;
  camera.width = 160;
  camera.height = 120;
  camera.fx = camera.fy = focal;
  camera.cx = 80;
  camera.cy = 60;
  return camera;
}

// Four vases standing on the floor about the origin, seen from above and in front.
std::unique_ptr<TestScene> VasesOnAFloor() {
  std::vector<TriangleMesh> vases;
  for (const Vec2d& at : {Vec2d(-0.25, -0.15), Vec2d(0.25, -0.15), Vec2d(-0.25, 0.15), Vec2d(0.25, 0.15)}) {
    vases.push_back(*MakeBuiltinObject("vase"));
    vases.back().Transform(Rigid3d(Mat3d::Identity(), Vec3d(at.x(), at.y(), 0)));
  }
  return FloorScene(std::move(vases), SmallCamera(130), LookAt(Vec3d(0, -0.9, 1.3), Vec3d::Zero(), Vec3d::UnitZ()));
}

// A lamp low among VasesOnAFloor's vases, casting shadows (a cube map: ShadowMapIsCube).
VirtualLight LampAmongTheVases() {
  VirtualLight lamp;
  lamp.type = VirtualLight::Type::kPoint;
  lamp.position = Vec3d(0.05, -0.03, 0.1);
  lamp.intensity = Vec3d(0.05, 0.045, 0.04);
  lamp.shadows = true;
  return lamp;
}

// A spot light among VasesOnAFloor's vases, high on one side and aimed down across them, its
// cones' edges on the floor in the projector's view: half angles 20 and `outer_deg` (35: the
// map frames the spot's cone, SpotFramesItsCone; over 60: a cube map).
VirtualLight SpotOverTheVases(double outer_deg) {
  VirtualLight spot;
  spot.type = VirtualLight::Type::kSpot;
  spot.position = Vec3d(-0.35, -0.1, 0.45);
  spot.direction = (Vec3d(0.1, 0.05, 0.0) - spot.position).normalized();
  spot.inner_cone_deg = 20;
  spot.outer_cone_deg = outer_deg;
  spot.intensity = Vec3d(0.3, 0.28, 0.25);
  spot.shadows = true;
  return spot;
}

// Frame options for the project's first viewer (the shading view) and first projector's
// response.
FrameOptions ViewerFrameOptions(const TestScene& scene) {
  FrameOptions options;
  options.viewer_position = scene.project.viewers[0].position;
  options.response = scene.project.projectors[0].response;
  return options;
}

// The renderer's visibility of `light` (its shadows on) at each pixel of the scene's projector:
// the frame with the light's shadows over the frame without, the scene's materials without
// ambient light and specular reflection (so that the ratio is LightFactor's visibility); NaN
// where the frame without is 0. With the coverage pass and the light's shadow map faces;
// `with_shadows`, when given, sees the renderer while it holds the light's shadow map.
struct LightVisibility {
  Coverage coverage;
  ImageF visibility;  // 1 channel
  int faces = 0;
};
LightVisibility RenderLightVisibility(
    const TestScene& scene, VirtualLight light, int shadow_map_size,
    const std::function<void(const ProjectorRenderer&, const Coverage&)>& with_shadows = nullptr,
    ShadowFilter filter = ShadowFilter::kTent) {
  ResolvedAppearance appearance = scene.appearance;
  appearance.ambient = Vec3d::Zero();
  for (auto& object : appearance.materials) {
    for (ResolvedMaterial& material : object) material.material.specular = Vec3d::Zero();
  }
  light.shadows = true;
  appearance.lights = {light};
  RendererOptions options;
  options.shadow_map_size = shadow_map_size;
  options.shadow_filter = filter;
  ProjectorRenderer renderer(scene.meshes, scene.reflectance, appearance, options);
  const FrameOptions frame_options = ViewerFrameOptions(scene);
  LightVisibility result;
  result.faces = renderer.ShadowMapFaces(0);
  result.coverage = renderer.RenderCoverage(scene.camera, scene.proj_from_world, 60.0);
  const ImageF shadowed = renderer.RenderLinearFrame(scene.camera, scene.proj_from_world, frame_options);
  if (with_shadows) with_shadows(renderer, result.coverage);
  light.shadows = false;
  renderer.SetLights({light});
  const ImageF unshadowed = renderer.RenderLinearFrame(scene.camera, scene.proj_from_world, frame_options);
  result.visibility = ImageF(scene.camera.width, scene.camera.height, 1, std::numeric_limits<float>::quiet_NaN());
  for (int y = 0; y < scene.camera.height; ++y) {
    for (int x = 0; x < scene.camera.width; ++x) {
      if (unshadowed.at(x, y, 0) > 0.0f) result.visibility.at(x, y) = shadowed.at(x, y, 0) / unshadowed.at(x, y, 0);
    }
  }
  return result;
}

TEST(ProjectorRenderer, CoveragePassAgreesWithTheCpuRayCaster) {
  Context();
  for (const char* example : {"vase_2proj.json", "palace_3proj.json", "wall_occluder_2proj.json"}) {
    const auto scene = LoadScene(example);
    ProjectorRenderer renderer(scene->meshes, scene->reflectance, scene->appearance);
    const Coverage gl = renderer.RenderCoverage(scene->camera, scene->proj_from_world, 60.0);
    const Coverage cpu = ComputeCoverageRayCast(scene->caster, scene->camera, scene->proj_from_world);
    const double size = scene->meshes[0].Bounds().sizes().norm();
    size_t agree = 0, both_hit = 0, close = 0, hits = 0;
    for (size_t i = 0; i < gl.lit.size(); ++i) {
      agree += gl.Hit(i) == cpu.Hit(i) && gl.lit[i] == cpu.lit[i];
      hits += cpu.Hit(i);
      if (gl.Hit(i) && cpu.Hit(i)) {
        ++both_hit;
        close += (gl.point_in_world[i] - cpu.point_in_world[i]).norm() < 1e-4 * size;
      }
    }
    const double agreement = double(agree) / gl.lit.size();
    const double closeness = double(close) / both_hit;
    std::printf("%s: hit and lit agree on %.2f%% of pixels; points within 1e-4 of the scene size on %.2f%% of %zu hits\n",
                example, 100 * agreement, 100 * closeness, both_hit);
    EXPECT_GT(hits, 1000u) << example;
    EXPECT_GE(agreement, 0.99) << example;
    EXPECT_GE(closeness, 0.99) << example;
  }
}

// The face of light `light`'s shadow map that holds `point`: the one whose clip w (the
// distance along its axis) is largest (renderer.h); 0 for a map of one view.
int ShadowFaceOf(const ProjectorRenderer& renderer, size_t light, const Vec3d& point) {
  int best = 0;
  for (int face = 1; face < renderer.ShadowMapFaces(light); ++face) {
    if ((renderer.ShadowClipFromWorld(light, face) * point.homogeneous()).w() >
        (renderer.ShadowClipFromWorld(light, best) * point.homogeneous()).w()) {
      best = face;
    }
  }
  return best;
}

// An independent CPU version of the renderer's filtered shadow test (frame.frag's
// ShadowVisibility): the light's depth map at a texel is the depth of the first surface a
// ray through the texel centre meets (Embree, where GL rasterises), compared GL_LEQUAL with
// the point's depth, moved along its normal by the renderer's offset; 2 x 2 taps half a
// texel apart, each the bilinear blend of its four texels' comparisons (clamped to the
// edge). A cube map's face is the one with the largest clip w (ShadowFaceOf), its taps read
// that face. The map's polygon offset (one unit of depth, no slope term) is not modelled.
double ReferenceShadowVisibility(const TestScene& scene, const ProjectorRenderer& renderer, size_t light,
                                 const Vec3d& point, const Vec3d& normal) {
  const int size = renderer.ShadowMapSize(light);
  const Vec3d moved = point + renderer.ShadowNormalOffset(light, point) * normal;
  const Mat4d clip_from_world = renderer.ShadowClipFromWorld(light, ShadowFaceOf(renderer, light, moved));
  const Mat4d world_from_clip = clip_from_world.inverse();
  const Vec4d clip = clip_from_world * moved.homogeneous();
  const Vec3d coord = (clip.head<3>() / clip.w()) * 0.5 + Vec3d::Constant(0.5);
  if ((coord.array() < 0.0).any() || (coord.array() > 1.0).any()) return 1.0;
  auto texel_depth = [&](int tx, int ty) {
    tx = std::clamp(tx, 0, size - 1);
    ty = std::clamp(ty, 0, size - 1);
    const double x = (tx + 0.5) / size * 2 - 1, y = (ty + 0.5) / size * 2 - 1;
    const Vec4d a = world_from_clip * Vec4d(x, y, -1, 1), b = world_from_clip * Vec4d(x, y, 1, 1);
    const Vec3d from = a.head<3>() / a.w(), to = b.head<3>() / b.w();
    Ray ray;
    ray.origin = from.cast<float>();
    ray.direction = (to - from).cast<float>();
    ray.t_far = 1.0f;
    const RayHit hit = scene.caster.Intersect(ray);
    if (!hit.hit) return 1.0;  // cleared to far
    const Vec4d h = clip_from_world * (from + double(hit.t) * (to - from)).homogeneous();
    return h.z() / h.w() * 0.5 + 0.5;
  };
  // The tent's 2 x 2 bilinear taps half a texel apart, or one bilinear tap.
  const std::vector<Vec2d> taps = renderer.shadow_filter() == ShadowFilter::kTent
                                      ? std::vector<Vec2d>{Vec2d(-0.5, -0.5), Vec2d(0.5, -0.5), Vec2d(-0.5, 0.5), Vec2d(0.5, 0.5)}
                                      : std::vector<Vec2d>{Vec2d(0, 0)};
  double sum = 0;
  for (const Vec2d& offset : taps) {
    const Vec2d t = coord.head<2>() * size + offset - Vec2d(0.5, 0.5);
    const int x0 = int(std::floor(t.x())), y0 = int(std::floor(t.y()));
    const double fx = t.x() - x0, fy = t.y() - y0;
    for (int k = 0; k < 4; ++k) {
      const int dx = k & 1, dy = k >> 1;
      const double weight = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
      if (weight > 0) sum += weight * (coord.z() <= texel_depth(x0 + dx, y0 + dy) ? 1.0 : 0.0);
    }
  }
  return sum / static_cast<double>(taps.size());
}

// The CPU reference of one lit coverage pixel: shading/ formulas with the CPU shadow filter.
double ReferenceDrive(const TestScene& scene, const Coverage& c, size_t i, int channel, const Vec3d& viewer,
                      const ProjectorResponse& response, double brightness, const ProjectorRenderer& renderer,
                      Vec3d* linear_out, double weight = 1.0) {
  const Vec3d point = c.point_in_world[i].cast<double>(), normal = c.normal_in_world[i].cast<double>();
  const ResolvedMaterial& material = scene.appearance.materials[c.object_id[i]][c.material_id[i]];
  SurfaceMaterial surface = material.material;
  surface.albedo = AlbedoAt(material, c.uv[i].cast<double>());
  std::vector<LightAtPoint> lights;
  for (size_t l = 0; l < scene.appearance.lights.size(); ++l) {
    const VirtualLight& light = scene.appearance.lights[l];
    const double visibility = light.shadows ? ReferenceShadowVisibility(scene, renderer, l, point, normal) : 1.0;
    lights.push_back(EvaluateLight(light, point, visibility));
  }
  const Vec3d radiance = ShadeVirtual(point, normal, viewer, surface, lights, scene.appearance.ambient);
  const Vec3d intensity = RequiredIntensity(radiance, point, normal, scene.proj_from_world.InverseOrigin(),
                                            scene.reflectance[c.object_id[i]], std::cos(60.0 * M_PI / 180.0));
  const Vec3d linear = LinearValue(intensity, weight, brightness, response);
  if (linear_out) *linear_out = linear;
  return EncodeDrive(linear[channel], channel, response);
}

// Storage the GL cannot give is a GlResourceError saying what was asked (a frame one texel
// wider than the driver's largest texture, one row high so that memory is not the limit), and
// the renderer still works for a frame that fits.
TEST(ProjectorRenderer, TargetsTheGlCannotHoldAreResourceErrors) {
  Context();
  const auto scene = LoadScene("vase_2proj.json");
  ProjectorRenderer renderer(scene->meshes, scene->reflectance, scene->appearance);
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  const PinholeCamera& camera = scene->camera;
  const Rigid3d& pose = scene->proj_from_world;
  PinholeCamera too_wide = camera;
  too_wide.width = max_size + 1;
  too_wide.height = 1;
  try {
    renderer.RenderCoverage(too_wide, pose, 60.0);
    ADD_FAILURE() << "no error";
  } catch (const GlResourceError& e) {
    EXPECT_EQ(std::string(e.what()), fmt::format("the GL cannot hold a {}x1 render target (out of memory, or beyond its "
                                                 "largest texture of {} per side)",
                                                 max_size + 1, max_size));
  }
  EXPECT_GT(renderer.RenderCoverage(camera, pose, 60.0).NumLit(), 0u);
}

TEST(ProjectorRenderer, FramePassEqualsTheCpuReferenceAtTheCoveragePoints) {
  Context();
  // The wall and occluder as two objects (plaster without specular reflection, reflectance
  // 0.8; checker with it, 0.45): each pixel finds its object's reflectance and material, also
  // where the checker's material comes after 3001 others (slot 3002, which a half float
  // would round).
  // The vases on a floor have a point light among them, whose shadows come from a cube map,
  // or a spot light over them with its cones' edges in view (its map one view of its cone, or
  // for a cone wider than 120 degrees a cube map). The palace and the vases with the lamp
  // again with the bilinear shadow filter (one view, and a cube map).
  for (const std::string example :
       {"vase_2proj.json", "palace_3proj.json", "wall_occluder_2proj.json split", "wall_occluder_2proj.json split after 3001",
        "vases on a floor", "vases under a spot", "vases under a wide spot", "palace_3proj.json bilinear",
        "vases on a floor bilinear"}) {
    const bool split = example.find(" split") != std::string::npos;
    const int unused_groups = example.find(" after 3001") != std::string::npos ? 3001 : 0;
    std::unique_ptr<TestScene> scene;
    RendererOptions renderer_options;
    if (example.find(" bilinear") != std::string::npos) renderer_options.shadow_filter = ShadowFilter::kBilinear;
    if (example.find("vases on a floor") == 0) {
      renderer_options.shadow_map_size = 1024;  // six faces
      scene = VasesOnAFloor();
      scene->appearance.lights = {LampAmongTheVases()};
      scene->appearance.ambient = Vec3d::Constant(0.02);
    } else if (example.find("under a") != std::string::npos) {
      renderer_options.shadow_map_size = 1024;
      scene = VasesOnAFloor();
      scene->appearance.lights = {SpotOverTheVases(example.find("wide") != std::string::npos ? 75 : 35)};
      scene->appearance.ambient = Vec3d::Constant(0.02);
    } else {
      scene = split ? SplitByMaterial(LoadScene(example.substr(0, example.find(' '))), {0.8, 0.45}, unused_groups)
                    : LoadScene(example.substr(0, example.find(' ')));
    }
    ProjectorRenderer renderer(scene->meshes, scene->reflectance, scene->appearance, renderer_options);
    const Coverage coverage = renderer.RenderCoverage(scene->camera, scene->proj_from_world, 60.0);
    if (split) {
      std::vector<size_t> lit_per_object(scene->meshes.size(), 0);
      for (size_t i = 0; i < coverage.lit.size(); ++i) lit_per_object[std::max(coverage.object_id[i], 0)] += coverage.lit[i];
      for (size_t m = 0; m < lit_per_object.size(); ++m) EXPECT_GT(lit_per_object[m], 200u) << "object " << m;
    }
    FrameOptions options = ViewerFrameOptions(*scene);
    // Blend weights that change from pixel to pixel in both directions, none of them 0, so
    // that a weight image read flipped or transposed shows at most pixels.
    ImageF weights(scene->camera.width, scene->camera.height, 1);
    for (int y = 0; y < weights.height(); ++y) {
      for (int x = 0; x < weights.width(); ++x) weights.at(x, y) = 0.3f + 0.7f * float((x + 3 * y) % 11) / 10.0f;
    }
    options.weights = &weights;
    const ImageF linear = renderer.RenderLinearFrame(scene->camera, scene->proj_from_world, options);
    // s from the frame itself (the 99.9th percentile fits), as the render job does.
    std::vector<double> values;
    for (float v : linear.values()) values.push_back(v);
    const double s = AutomaticBrightnessScale(values, 99.9);
    const Image16 frame = renderer.EncodeFrame(linear, scene->camera, s, options.response);
    size_t lit = 0, within = 0;
    // The pixels on a shadow's filtered edge (the reference's visibility of the first light
    // strictly between 0 and 1), where the two filters differ: most of them agree too.
    size_t edge = 0, edge_within = 0;
    double worst = 0;
    for (int y = 0; y < scene->camera.height; ++y) {
      for (int x = 0; x < scene->camera.width; ++x) {
        const size_t i = coverage.Index(x, y);
        if (!coverage.lit[i]) continue;
        ++lit;
        bool ok = true;
        for (int c = 0; c < 3; ++c) {
          const double reference = ReferenceDrive(*scene, coverage, i, c, options.viewer_position, options.response, s,
                                                  renderer, nullptr, weights.at(x, y));
          const double rendered = frame.at(x, y, c) / 65535.0;
          worst = std::max(worst, std::abs(rendered - reference));
          ok = ok && std::abs(rendered - reference) <= 1.0 / 255.0;
        }
        within += ok;
        if (!scene->appearance.lights.empty() && scene->appearance.lights[0].shadows) {
          const double visibility = ReferenceShadowVisibility(*scene, renderer, 0, coverage.point_in_world[i].cast<double>(),
                                                              coverage.normal_in_world[i].cast<double>());
          if (visibility > 0 && visibility < 1) {
            ++edge;
            edge_within += ok;
          }
        }
      }
    }
    const double share = double(within) / lit;
    std::printf("%s: %.2f%% of %zu lit pixels within 1/255 of the CPU reference (worst %.3f), %zu of %zu on shadow edges, s = %.4g\n",
                example.c_str(), 100 * share, lit, worst, edge_within, edge, s);
    EXPECT_GT(lit, 1000u);
    EXPECT_GE(share, 0.995) << example;
    if (edge >= 20) {
      EXPECT_GE(double(edge_within) / edge, 0.9) << example;
    }
  }
}

TEST(ProjectorRenderer, SupersamplingIsTheBoxFilterOfAFinerFrame) {
  // k x k supersampling equals rendering the projector at k times its resolution (intrinsics
  // scaled) and averaging each k x k block on the CPU.
  Context();
  const auto scene = LoadScene("palace_3proj.json");
  ProjectorRenderer renderer(scene->meshes, scene->reflectance, scene->appearance);
  FrameOptions options = ViewerFrameOptions(*scene);
  constexpr int k = 2;
  options.supersampling = k;
  const ImageF supersampled = renderer.RenderLinearFrame(scene->camera, scene->proj_from_world, options);
  const PinholeCamera fine = scene->camera.Scaled(k, k * scene->camera.width, k * scene->camera.height);
  options.supersampling = 1;
  const ImageF fine_frame = renderer.RenderLinearFrame(fine, scene->proj_from_world, options);
  double worst = 0, peak = 0;
  for (int y = 0; y < scene->camera.height; ++y) {
    for (int x = 0; x < scene->camera.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (int dy = 0; dy < k; ++dy) {
          for (int dx = 0; dx < k; ++dx) sum += fine_frame.at(k * x + dx, k * y + dy, c);
        }
        worst = std::max(worst, std::abs(sum / (k * k) - supersampled.at(x, y, c)));
        peak = std::max<double>(peak, supersampled.at(x, y, c));
      }
    }
  }
  EXPECT_GT(peak, 0.1);
  EXPECT_LT(worst, 1e-5 * peak);
}

TEST(ProjectorRenderer, EncodingMatchesTheResponseForGammaAndLut) {
  Context();
  const auto scene = LoadScene("vase_2proj.json");
  ProjectorRenderer renderer(scene->meshes, scene->reflectance, scene->appearance);
  PinholeCamera camera = scene->camera;
  ImageF ramp(camera.width, camera.height, 3);
  for (int y = 0; y < ramp.height(); ++y) {
    for (int x = 0; x < ramp.width(); ++x) {
      for (int c = 0; c < 3; ++c) ramp.at(x, y, c) = float((x + 0.3 * c * y) / ramp.width());
    }
  }
  ProjectorResponse gamma;
  gamma.gamma = 2.4;
  gamma.black_level = 0.02;
  ProjectorResponse lut = gamma;
  for (int i = 0; i <= 32; ++i) lut.lut.push_back({std::pow(i / 32.0, 2.0), std::pow(i / 32.0, 2.3), i / 32.0});
  for (const ProjectorResponse& response : {gamma, lut}) {
    const Image16 frame = renderer.EncodeFrame(ramp, camera, 0.9, response);
    double worst = 0;
    for (int y = 0; y < ramp.height(); ++y) {
      for (int x = 0; x < ramp.width(); ++x) {
        for (int c = 0; c < 3; ++c) {
          const double expected = EncodeDrive(0.9 * ramp.at(x, y, c), c, response);
          worst = std::max(worst, std::abs(frame.at(x, y, c) / 65535.0 - expected));
        }
      }
    }
    EXPECT_LT(worst, 2e-4) << (response.lut.empty() ? "gamma" : "lut");
  }
}

TEST(ProjectorRenderer, LensDistortionIsPreDistortedSoPhysicalPixelsLandRight) {
  Context();
  const auto scene = LoadScene("vase_2proj.json");
  ProjectorRenderer renderer(scene->meshes, scene->reflectance, scene->appearance);
  PinholeCamera camera = scene->camera;
  camera.distortion = {-0.2, 0.05, 0, 0};
  // A frame whose value is its own ideal (pinhole) x coordinate: after pre-distortion, each
  // physical pixel must show the ideal x where its distorted ray goes.
  ImageF ideal_x(camera.width, camera.height, 3);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      for (int c = 0; c < 3; ++c) ideal_x.at(x, y, c) = float((x + 0.5) / camera.width);
    }
  }
  ProjectorResponse linear_response;
  linear_response.gamma = 1.0;
  const Image16 frame = renderer.EncodeFrame(ideal_x, camera, 1.0, linear_response);
  PinholeCamera ideal = camera;
  ideal.distortion = LensDistortion();
  double worst = 0;
  for (int y = 10; y < camera.height - 10; y += 7) {
    for (int x = 10; x < camera.width - 10; x += 7) {
      const Vec3d ray = camera.Unproject(Vec2d(x + 0.5, y + 0.5));
      const double expected = ideal.Project(ray)->x() / camera.width;
      if (expected < 0.02 || expected > 0.98) continue;
      worst = std::max(worst, std::abs(frame.at(x, y, 0) / 65535.0 - expected));
    }
  }
  EXPECT_LT(worst, 2e-3);
}

TEST(ProjectorRenderer, EncodedFrameOnTheGpuEqualsTheTwoStepPath) {
  Context();
  const auto scene = LoadScene("palace_3proj.json");
  ProjectorRenderer renderer(scene->meshes, scene->reflectance, scene->appearance);
  FrameOptions options = ViewerFrameOptions(*scene);
  const Image16 two_step = renderer.EncodeFrame(renderer.RenderLinearFrame(scene->camera, scene->proj_from_world, options),
                                                scene->camera, 1.7, options.response);
  const Image16 one_step = renderer.RenderEncodedFrame(scene->camera, scene->proj_from_world, options, 1.7);
  int worst = 0;
  for (size_t i = 0; i < one_step.values().size(); ++i) {
    worst = std::max(worst, std::abs(int(one_step.values()[i]) - int(two_step.values()[i])));
  }
  EXPECT_LE(worst, 2);  // of 65535: the float target vs the uploaded RGB32F copy
}

// A gray (1-channel) or gray + alpha (2-channel) texture, as a grayscale PNG gives, shades
// as its gray in every channel: the frames equal those of the same gray stored as rgb (the
// rgb path is the one checked against the CPU reference above). GL alone gives gray in red
// and 0 in green and blue, or alpha in green.
TEST(ProjectorRenderer, GrayTexturesShadeAsTheirGrayInEveryChannel) {
  Context();
  const auto scene = LoadScene("palace_3proj.json");
  // Each texture's red channel, stored with 1, 2 (alpha a ramp that must not show) or 3
  // channels.
  auto with_gray_textures = [&](int channels) {
    ResolvedAppearance appearance = scene->appearance;
    for (auto& materials : appearance.materials) {
      for (ResolvedMaterial& material : materials) {
        if (!material.texture) continue;
        const ImageF& rgb = *material.texture;
        auto gray = std::make_shared<ImageF>(rgb.width(), rgb.height(), channels);
        for (int y = 0; y < rgb.height(); ++y) {
          for (int x = 0; x < rgb.width(); ++x) {
            for (int c = 0; c < channels; ++c) {
              gray->at(x, y, c) = (channels == 2 && c == 1) ? float(x) / rgb.width() : rgb.at(x, y, 0);
            }
          }
        }
        material.texture = gray;
      }
    }
    return appearance;
  };
  const FrameOptions options = ViewerFrameOptions(*scene);
  auto frame = [&](const ResolvedAppearance& appearance) {
    ProjectorRenderer renderer(scene->meshes, scene->reflectance, appearance);
    return renderer.RenderLinearFrame(scene->camera, scene->proj_from_world, options);
  };
  const ImageF expected = frame(with_gray_textures(3));
  double peak = 0;
  for (float v : expected.values()) peak = std::max<double>(peak, v);
  ASSERT_GT(peak, 0.05);
  for (int channels : {1, 2}) {
    const ImageF actual = frame(with_gray_textures(channels));
    double worst = 0;
    for (size_t i = 0; i < expected.values().size(); ++i) {
      worst = std::max<double>(worst, std::abs(actual.values()[i] - expected.values()[i]));
    }
    EXPECT_LT(worst, 1e-6 * peak) << channels << " channels";
  }
}

// Deferred texturing (the shading pass samples each pixel's base colour at the texture
// coordinates the geometry pass stored) gives the frames of sampling every texture in the
// geometry pass, on the palace (its textures of one size) and on a mix: textures of two sizes
// (with deferred_texture_sizes 1 the second size is sampled in the geometry pass), a gray
// one, a material without, and two materials sharing one image with different albedos (two
// layers), its texture coordinates moved by whole repeats to below 0 for the deferred frames
// (the textures repeat, so the frames are the same). Either way the base colour is rounded to
// half floats; the texture coordinates differ by the deferred ones' 24-bit fixed point.
TEST(ProjectorRenderer, DeferredTexturesShadeAsTexturesSampledInTheGeometryPass) {
  Context();
  const auto scene = LoadScene("palace_3proj.json");
  ResolvedAppearance mixed = scene->appearance;
  std::vector<ResolvedMaterial>& materials = mixed.materials.at(0);
  ASSERT_EQ(materials.size(), 5u);
  const ImageF& first = *materials[0].texture;
  auto smaller = std::make_shared<ImageF>(first.width() / 2, 3 * first.height() / 4, 3);
  for (int y = 0; y < smaller->height(); ++y) {
    for (int x = 0; x < smaller->width(); ++x) {
      for (int c = 0; c < 3; ++c) smaller->at(x, y, c) = materials[1].texture->at(2 * x, y, c);
    }
  }
  materials[1].texture = smaller;
  materials[2].texture = nullptr;
  materials[2].material.albedo = Vec3d(0.6, 0.5, 0.4);
  auto gray = std::make_shared<ImageF>(first.width(), first.height(), 1);
  for (int y = 0; y < gray->height(); ++y) {
    for (int x = 0; x < gray->width(); ++x) gray->at(x, y) = materials[3].texture->at(x, y, 1);
  }
  materials[3].texture = gray;
  materials[4].texture = materials[0].texture;
  materials[4].material.albedo = Vec3d(0.7, 0.9, 0.8);
  std::vector<TriangleMesh> moved = scene->meshes;
  for (Vec2f& uv : moved.at(0).uvs) uv -= Vec2f(6.0f, 3.0f);  // the palace's run from 0 to 5 and 2
  const FrameOptions options = ViewerFrameOptions(*scene);
  for (const bool mix : {false, true}) {
    auto frame = [&](int deferred_texture_sizes, const std::vector<TriangleMesh>& meshes) {
      RendererOptions renderer_options;
      renderer_options.deferred_texture_sizes = deferred_texture_sizes;
      renderer_options.shadow_map_size = 1024;
      ProjectorRenderer renderer(meshes, scene->reflectance, mix ? mixed : scene->appearance, renderer_options);
      return renderer.RenderLinearFrame(scene->camera, scene->proj_from_world, options);
    };
    const ImageF in_geometry_pass = frame(0, scene->meshes);
    double peak = 0;
    for (float v : in_geometry_pass.values()) peak = std::max<double>(peak, v);
    ASSERT_GT(peak, 0.05);
    for (const int sizes : {1, 8}) {
      const ImageF deferred = frame(sizes, mix ? moved : scene->meshes);
      double worst = 0;
      size_t equal = 0;
      for (size_t i = 0; i < deferred.values().size(); ++i) {
        const double difference = std::abs(deferred.values()[i] - in_geometry_pass.values()[i]);
        worst = std::max(worst, difference);
        equal += difference == 0;
      }
      const double share = double(equal) / double(deferred.values().size());
      std::printf("%s, %d deferred sizes: %.3f%% of values equal, worst %.2e of the peak\n", mix ? "mixed" : "palace", sizes,
                  100 * share, worst / peak);
      EXPECT_GE(share, 0.999) << mix << " " << sizes;  // the moved coordinates are a few bits coarser
      EXPECT_LE(worst, peak / 2048) << mix << " " << sizes;  // a half float's step (11 bits) of a base colour
    }
  }
}

// Two lights to add to an example's one: a directional light with shadows and a point light
// without, so that frames have every kind of light.
std::vector<VirtualLight> TwoMoreLights() {
  VirtualLight directional;
  directional.type = VirtualLight::Type::kDirectional;
  directional.direction = Vec3d(0.3, 0.6, -0.7).normalized();
  directional.intensity = Vec3d(0.4, 0.4, 0.5);
  VirtualLight unshadowed;
  unshadowed.position = Vec3d(-0.7, -0.9, 0.4);
  unshadowed.intensity = Vec3d(0.2, 0.25, 0.2);
  unshadowed.shadows = false;
  return {directional, unshadowed};
}

// A renderer keeping the parts of `cached_views` projector views and one keeping none, alike
// otherwise (1024 x 1024 shadow maps), for comparing frames with a kept part against frames
// shaded from scratch.
struct KeptAndScratch {
  ProjectorRenderer kept, scratch;
  KeptAndScratch(const TestScene& scene, int cached_views)
      : kept(scene.meshes, scene.reflectance, scene.appearance, Options(cached_views)),
        scratch(scene.meshes, scene.reflectance, scene.appearance, Options(0)) {}
  static RendererOptions Options(int cached_views) {
    RendererOptions options;
    options.cached_views = cached_views;
    options.shadow_map_size = 1024;
    return options;
  }
};

// Frames drawn with a kept view-independent part equal frames shaded from scratch (a
// renderer keeping none), through a moving viewer, weights changed in place (some to 0 and
// back, which the kept part must hold for), a new gain and maximum intensity (all reusing the
// part), a new theta_max (shading it anew), two projector views taking turns in one slot, a
// distorted lens with a LUT response, and four lights (point and directional, with and
// without shadows, so that both part textures are used).
TEST(ProjectorRenderer, KeptPartFramesEqualFramesShadedFromScratch) {
  Context();
  auto scene = LoadScene("vase_2proj.json");
  for (const VirtualLight& light : TwoMoreLights()) scene->appearance.lights.push_back(light);
  VirtualLight fourth = scene->appearance.lights[0];
  fourth.position = fourth.position + Vec3d(-0.5, 0.3, 0.2);
  fourth.intensity *= 0.4;
  scene->appearance.lights.push_back(fourth);
  ASSERT_EQ(scene->appearance.lights.size(), 4u);
  KeptAndScratch renderers(*scene, 1);
  ProjectorRenderer& kept = renderers.kept;
  ProjectorRenderer& scratch = renderers.scratch;

  Projector second = scene->project.projectors[1];
  second.Resize(160);
  ImageF weights(scene->camera.width, scene->camera.height, 1, 1.0f);
  FrameOptions options = ViewerFrameOptions(*scene);
  options.weights = &weights;
  struct Step {
    const char* what;
    bool reuses;
  };
  const std::vector<Step> steps = {{"first frame", false},      {"viewer moved", true},     {"viewer moved again", true},
                                   {"weights zeroed", true},    {"weights changed", true},  {"viewer moved", true},
                                   {"gain changed", true},      {"max intensity changed", true},
                                   {"theta_max changed", false}, {"other projector", false}, {"first projector", false},
                                   {"viewer moved", true}};
  double worst_linear = 0;
  int worst_drive = 0;
  for (size_t k = 0; k < steps.size(); ++k) {
    const std::string what = steps[k].what;
    options.viewer_position = scene->project.viewers[0].position + Vec3d(0.05 * k, -0.03 * k, 0.02 * k);
    if (what == "weights zeroed") {
      for (int y = 0; y < weights.height() / 2; ++y) {
        for (int x = 0; x < weights.width(); ++x) weights.at(x, y) = 0.0f;
      }
    }
    if (what == "weights changed") {
      for (int y = 0; y < weights.height() / 2; ++y) {
        for (int x = 0; x < weights.width(); ++x) weights.at(x, y) = 0.25f + 0.5f * float(x) / float(weights.width());
      }
    }
    if (what == "gain changed") options.response.gain = Vec3d(0.8, 1.1, 0.9);
    if (what == "max intensity changed") options.response.max_intensity *= 1.7;
    if (what == "theta_max changed") options.theta_max_deg = 50;
    const bool other = what == "other projector";
    const PinholeCamera& camera = other ? *second.intrinsics : scene->camera;
    const Rigid3d& pose = other ? *second.proj_from_world : scene->proj_from_world;
    const ImageF expected = scratch.RenderLinearFrame(camera, pose, options);
    const ImageF actual = kept.RenderLinearFrame(camera, pose, options);
    EXPECT_EQ(kept.LastFrameReusedPart(), steps[k].reuses) << k << ": " << what;
    EXPECT_FALSE(scratch.LastFrameReusedPart());
    double peak = 0;
    for (float v : expected.values()) peak = std::max(peak, double(v));
    ASSERT_GT(peak, 0.0);
    for (size_t i = 0; i < actual.values().size(); ++i) {
      worst_linear = std::max(worst_linear, std::abs(double(actual.values()[i]) - expected.values()[i]) / peak);
    }
    // The one-pass encoded frame goes through the same part (reused from the linear frame).
    const Image16 drive_expected = scratch.RenderEncodedFrame(camera, pose, options, 1.0 / peak);
    const Image16 drive_actual = kept.RenderEncodedFrame(camera, pose, options, 1.0 / peak);
    EXPECT_TRUE(kept.LastFrameReusedPart()) << k << ": " << what;
    for (size_t i = 0; i < drive_actual.values().size(); ++i) {
      worst_drive = std::max(worst_drive, std::abs(int(drive_actual.values()[i]) - int(drive_expected.values()[i])));
    }
  }
  // A distorted lens (the encoding pass pre-distorts the kept part's linear frame) with a
  // LUT response, the viewer moving.
  PinholeCamera distorted = scene->camera;
  distorted.distortion.k1 = -0.08;
  distorted.distortion.p2 = 0.002;
  options.response.lut.clear();
  for (int i = 0; i <= 16; ++i) options.response.lut.push_back({std::pow(i / 16.0, 2.2), std::pow(i / 16.0, 2.0), i / 16.0});
  for (int k = 0; k < 3; ++k) {
    options.viewer_position = scene->project.viewers[0].position + Vec3d(0.0, 0.04 * k, 0.0);
    const Image16 expected = scratch.RenderEncodedFrame(distorted, scene->proj_from_world, options, 2.0);
    const Image16 actual = kept.RenderEncodedFrame(distorted, scene->proj_from_world, options, 2.0);
    EXPECT_EQ(kept.LastFrameReusedPart(), k > 0) << "distorted frame " << k;
    for (size_t i = 0; i < actual.values().size(); ++i) {
      worst_drive = std::max(worst_drive, std::abs(int(actual.values()[i]) - int(expected.values()[i])));
    }
  }
  std::printf("kept part vs shaded from scratch: largest linear difference %.2g of the peak, drive %d of 65535\n",
              worst_linear, worst_drive);
  EXPECT_LE(worst_linear, 1e-5);
  EXPECT_LE(worst_drive, 2);
}

// Four renderers of `scene` with `options` but for two of their fields: kept views
// (cached_views 1) with `toggled` on and off, then frames from scratch (0) with it on and off.
std::array<std::unique_ptr<ProjectorRenderer>, 4> KeptAndScratchWithAndWithout(const TestScene& scene,
                                                                              const RendererOptions& options,
                                                                              bool RendererOptions::*toggled) {
  std::array<std::unique_ptr<ProjectorRenderer>, 4> renderers;
  for (int r = 0; r < 4; ++r) {
    RendererOptions o = options;
    o.cached_views = r < 2 ? 1 : 0;
    o.*toggled = r % 2 == 0;
    renderers[r] = std::make_unique<ProjectorRenderer>(scene.meshes, scene.reflectance, scene.appearance, o);
  }
  return renderers;
}

// Steps of the tests that compare renderers frame by frame: weights 0 over the left third of
// the frame (another projector lights it), and the first light moved (position and direction)
// in every renderer.
void ZeroTheLeftThird(ImageF* weights) {
  for (int y = 0; y < weights->height(); ++y) {
    for (int x = 0; x < weights->width() / 3; ++x) weights->at(x, y) = 0.0f;
  }
}
void MoveTheFirstLight(std::vector<VirtualLight>* lights,
                       const std::array<std::unique_ptr<ProjectorRenderer>, 4>& renderers) {
  (*lights)[0].position += Vec3d(0.05, 0.0, 0.03);
  (*lights)[0].direction = ((*lights)[0].direction + Vec3d(0.05, 0.0, 0.0)).normalized();
  for (const auto& renderer : renderers) renderer->SetLights(*lights);
}

// RendererOptions::skip_unlit_pixels: the stencil test leaves out of the shading pass the
// pixels it would give 0 as unlit (facing away, beyond theta_max), and no others. With and
// without it, kept views and frames from scratch are the same bit for bit (linear and
// encoded) through a first frame (a kept part resolving its deferred textures everywhere), a
// moving viewer, weights with zeros, theta_max widened after the part was kept (its pixels
// left out before are shaded now) and narrowed, a light moved (mode 3) and supersampling.
// Where the GL exports stencil values, the pixels shaded are between the coverage pass's lit
// pixels with cos theta_p a level above cos theta_max and its hits with cos theta_p two levels
// below (both passes keep the same nearest surfaces, culling alike): every lit pixel, and no
// unlit one further than the levels' step from theta_max.
TEST(ProjectorRenderer, SkippingUnlitPixelsChangesNoFrame) {
  Context();
  const bool stencil = epoxy_has_gl_extension("GL_ARB_shader_stencil_export");
  for (const std::string example : {"vase_2proj.json", "palace_3proj.json"}) {
    const auto scene = LoadScene(example);
    RendererOptions options;
    options.shadow_map_size = 512;
    options.time_passes = true;
    // Kept views, and frames from scratch: skipping, and not.
    const auto renderers = KeptAndScratchWithAndWithout(*scene, options, &RendererOptions::skip_unlit_pixels);
    ImageF weights(scene->camera.width, scene->camera.height, 1, 1.0f);
    FrameOptions frame = ViewerFrameOptions(*scene);
    frame.weights = &weights;
    std::vector<VirtualLight> lights = scene->appearance.lights;
    for (const std::string what : {"first frame", "viewer moved", "weights zeroed", "theta_max widened",
                                   "theta_max narrowed", "light moved", "supersampled"}) {
      const std::string where = example + ", " + what;
      frame.viewer_position += Vec3d(0.04, -0.02, 0.01);
      if (what == "weights zeroed") ZeroTheLeftThird(&weights);
      if (what == "theta_max widened") frame.theta_max_deg = 80;
      if (what == "theta_max narrowed") frame.theta_max_deg = 35;
      if (what == "light moved") MoveTheFirstLight(&lights, renderers);
      frame.supersampling = what == "supersampled" ? 2 : 1;
      std::array<ImageF, 4> linear;
      std::array<int64_t, 4> shaded{};
      for (size_t r = 0; r < renderers.size(); ++r) {
        linear[r] = renderers[r]->RenderLinearFrame(scene->camera, scene->proj_from_world, frame);
        shaded[r] = renderers[r]->LastPassTimes().shaded_pixels;
      }
      EXPECT_EQ(renderers[0]->LastFrameReusedPart(), what == "viewer moved" || what == "weights zeroed") << where;
      EXPECT_EQ(linear[0].values(), linear[1].values()) << where << " (kept view)";
      EXPECT_EQ(linear[2].values(), linear[3].values()) << where << " (from scratch)";
      if (frame.supersampling == 1) {
        const Image16 kept = renderers[0]->RenderEncodedFrame(scene->camera, scene->proj_from_world, frame, 0.5);
        EXPECT_EQ(kept.values(),
                  renderers[1]->RenderEncodedFrame(scene->camera, scene->proj_from_world, frame, 0.5).values())
            << where << " (kept view, encoded)";
        const Image16 scratch = renderers[2]->RenderEncodedFrame(scene->camera, scene->proj_from_world, frame, 0.5);
        EXPECT_EQ(scratch.values(),
                  renderers[3]->RenderEncodedFrame(scene->camera, scene->proj_from_world, frame, 0.5).values())
            << where << " (from scratch, encoded)";
      }
      if (!stencil || frame.supersampling != 1) continue;
      // The coverage pass's pixels by cos theta_p.
      const Coverage coverage =
          renderers[3]->RenderCoverage(scene->camera, scene->proj_from_world, frame.theta_max_deg);
      const double cos_max = std::cos(frame.theta_max_deg * M_PI / 180.0), level = 1.0 / 254;
      int64_t surely_lit = 0, maybe_lit = 0, hits = 0;
      for (size_t i = 0; i < coverage.lit.size(); ++i) {
        if (!coverage.Hit(i)) continue;
        ++hits;
        if (coverage.lit[i] && coverage.cos_theta[i] >= cos_max + level) ++surely_lit;
        if (coverage.cos_theta[i] >= cos_max - 2 * level) ++maybe_lit;
      }
      fmt::print("{}: {} of {} hits shaded ({} surely lit, {} maybe), {} without skipping\n", where, shaded[2], hits,
                 surely_lit, maybe_lit, shaded[3]);
      // A kept view's stencil values are its geometry pass's, but its first frame resolves its
      // surface texels everywhere (the palace's deferred textures), with no stencil test.
      if (what != "first frame") {
        EXPECT_EQ(shaded[0], shaded[2]) << where;
      }
      EXPECT_GE(shaded[2], surely_lit) << where;
      EXPECT_LE(shaded[2], maybe_lit) << where;
      EXPECT_EQ(shaded[1], shaded[3]) << where;
      EXPECT_EQ(shaded[3], hits) << where;  // without skipping, every pixel the geometry covers
    }
  }
}

// RendererOptions::write_frames_to_buffer: encoded frames written by the shading pass (or the
// encoding pass) into a buffer in Image16's layout are the same bit for bit as those through
// an RGBA16 texture, from kept views and from scratch, through a first frame, a moving viewer,
// weights with zeros, a new theta_max, a moved light (mode 3), a response LUT, another frame
// size (the buffer made again, an odd number of pixels per row; into an image of another
// size, made anew) and a distorted lens (the encoding pass pre-distorting); and so are
// EncodeFrame's.
TEST(ProjectorRenderer, FramesWrittenToABufferEqualThoseThroughATexture) {
  Context();
  for (const std::string example : {"vase_2proj.json", "palace_3proj.json"}) {
    const auto scene = LoadScene(example);
    RendererOptions options;
    options.shadow_map_size = 512;
    // Kept views, and frames from scratch: to a buffer, and through a texture.
    const auto renderers = KeptAndScratchWithAndWithout(*scene, options, &RendererOptions::write_frames_to_buffer);
    PinholeCamera camera = scene->camera;
    ImageF weights(camera.width, camera.height, 1, 1.0f);
    FrameOptions frame = ViewerFrameOptions(*scene);
    frame.weights = &weights;
    std::vector<VirtualLight> lights = scene->appearance.lights;
    std::array<Image16, 4> frames;  // kept from frame to frame, as a live show keeps them
    for (const std::string what : {"first frame", "viewer moved", "weights zeroed", "theta_max changed", "light moved",
                                   "response LUT", "smaller frame", "distorted lens"}) {
      const std::string where = example + ", " + what;
      frame.viewer_position += Vec3d(0.04, -0.02, 0.01);
      if (what == "weights zeroed") ZeroTheLeftThird(&weights);
      if (what == "theta_max changed") frame.theta_max_deg = 50;
      if (what == "light moved") MoveTheFirstLight(&lights, renderers);
      if (what == "response LUT") {
        for (int i = 0; i <= 32; ++i) frame.response.lut.push_back({std::pow(i / 32.0, 2.0), std::pow(i / 32.0, 2.3), i / 32.0});
      }
      if (what == "smaller frame") {
        camera = camera.Scaled(0.5, camera.width / 2 + 1, camera.height / 2 + 1);
        ASSERT_EQ(camera.width % 2, 1) << where;
        weights = ImageF(camera.width, camera.height, 1, 0.75f);
      }
      if (what == "distorted lens") camera.distortion.k1 = -0.08;
      for (size_t r = 0; r < renderers.size(); ++r) {
        renderers[r]->RenderEncodedFrame(camera, scene->proj_from_world, frame, 0.5, &frames[r]);
        ASSERT_EQ(frames[r].width(), camera.width) << where;
        ASSERT_EQ(frames[r].height(), camera.height) << where;
        ASSERT_EQ(frames[r].channels(), 3) << where;
      }
      EXPECT_EQ(renderers[0]->LastFrameReusedPart(), what == "viewer moved" || what == "weights zeroed" ||
                                                         what == "response LUT")
          << where;
      const ImageF linear = renderers[3]->RenderLinearFrame(camera, scene->proj_from_world, frame);
      EXPECT_EQ(renderers[2]->EncodeFrame(linear, camera, 0.5, frame.response).values(),
                renderers[3]->EncodeFrame(linear, camera, 0.5, frame.response).values())
          << where << " (EncodeFrame)";
      EXPECT_EQ(frames[0].values(), frames[1].values()) << where << " (kept view)";
      EXPECT_EQ(frames[2].values(), frames[3].values()) << where << " (from scratch)";
      int lit = 0;
      for (const uint16_t value : frames[0].values()) lit += value > 0;
      EXPECT_GT(lit, static_cast<int>(frames[0].values().size() / 100)) << where;  // not a black frame
    }
  }
}

// Two kept views taking turns, each with its own weights (a live show's projectors, drawn one
// after the other every frame): each view's part keeps its own weights, so frames reuse their
// parts and equal frames shaded from scratch, also after one view's weights change.
TEST(ProjectorRenderer, KeptViewsTakingTurnsKeepTheirOwnWeights) {
  Context();
  const auto scene = LoadScene("vase_2proj.json");
  KeptAndScratch renderers(*scene, 2);
  ProjectorRenderer& kept = renderers.kept;
  ProjectorRenderer& scratch = renderers.scratch;
  Projector second = scene->project.projectors[1];
  second.Resize(scene->camera.width);
  const std::array<PinholeCamera, 2> cameras = {scene->camera, *second.intrinsics};
  const std::array<Rigid3d, 2> poses = {scene->proj_from_world, *second.proj_from_world};
  // Weights ramping across the frame, one way for the first view and the other way for the
  // second, so that either's weights in the other's frame would show.
  std::array<ImageF, 2> weights;
  for (int v = 0; v < 2; ++v) {
    weights[v] = ImageF(cameras[v].width, cameras[v].height, 1);
    for (int y = 0; y < cameras[v].height; ++y) {
      for (int x = 0; x < cameras[v].width; ++x) {
        const float t = float(x) / float(cameras[v].width - 1);
        weights[v].at(x, y) = v == 0 ? t : 1.0f - t;
      }
    }
  }
  FrameOptions options = ViewerFrameOptions(*scene);
  double worst = 0;
  for (int round = 0; round < 4; ++round) {
    if (round == 2) {
      for (float& w : weights[1].values()) w *= 0.5f;  // the second view re-blended
    }
    for (int v = 0; v < 2; ++v) {
      options.viewer_position = scene->project.viewers[0].position + Vec3d(0.03 * round, 0.0, 0.01 * v);
      options.weights = &weights[v];
      const ImageF expected = scratch.RenderLinearFrame(cameras[v], poses[v], options);
      const ImageF actual = kept.RenderLinearFrame(cameras[v], poses[v], options);
      EXPECT_EQ(kept.LastFrameReusedPart(), round > 0) << "round " << round << ", view " << v;
      double peak = 0;
      for (float value : expected.values()) peak = std::max(peak, double(value));
      ASSERT_GT(peak, 0.0);
      for (size_t i = 0; i < actual.values().size(); ++i) {
        worst = std::max(worst, std::abs(double(actual.values()[i]) - expected.values()[i]) / peak);
      }
    }
  }
  EXPECT_LE(worst, 1e-6);
}

// With RendererOptions::time_passes, LastPassTimes has a time for each pass the last frame
// drew and 0 for the others (and the pixels its shading pass shaded, 0 where it drew none): a
// kept view's later frames draw no geometry, the encoding
// pass comes with a lens to pre-distort for or EncodeFrame, the bare render is one pass, and
// SetLights draws maps only for lights that moved. Timing changes no frame, and a renderer
// that does not time its passes reports 0 throughout.
TEST(ProjectorRenderer, TimedPassesAreThePassesEachFrameDraws) {
  Context();
  auto scene = LoadScene("vase_2proj.json");
  ASSERT_TRUE(scene->appearance.lights.at(0).shadows);
  RendererOptions options;
  options.cached_views = 1;
  options.shadow_map_size = 512;
  RendererOptions timed_options = options;
  timed_options.time_passes = true;
  ProjectorRenderer timed(scene->meshes, scene->reflectance, scene->appearance, timed_options);
  ProjectorRenderer untimed(scene->meshes, scene->reflectance, scene->appearance, options);
  struct Drawn {
    bool shadow_maps, geometry, shading, encoding;
    bool cleared = true;  // some target cleared (the times stay the last frame's until the next one)
  };
  const auto expect_drawn = [&](const Drawn& drawn, const std::string& what) {
    const PassTimes times = timed.LastPassTimes();
    EXPECT_EQ(times.shadow_maps_ms > 0, drawn.shadow_maps) << what << ": " << times.shadow_maps_ms;
    EXPECT_EQ(times.geometry_ms > 0, drawn.geometry) << what << ": " << times.geometry_ms;
    EXPECT_EQ(times.shading_ms > 0, drawn.shading) << what << ": " << times.shading_ms;
    EXPECT_EQ(times.encoding_ms > 0, drawn.encoding) << what << ": " << times.encoding_ms;
    EXPECT_EQ(times.clear_ms > 0, drawn.cleared) << what << ": " << times.clear_ms;
    EXPECT_EQ(times.shaded_pixels > 0, drawn.shading) << what << ": " << times.shaded_pixels;
    EXPECT_LE(times.shaded_pixels, int64_t{scene->camera.width} * scene->camera.height) << what;
    for (const double ms : {times.shadow_maps_ms, times.geometry_ms, times.shading_ms, times.encoding_ms, times.clear_ms}) {
      EXPECT_GE(ms, 0.0) << what;
      EXPECT_LT(ms, 60e3) << what;  // a minute: far beyond any pass of this 160 x 120 frame
    }
    const PassTimes none = untimed.LastPassTimes();
    for (const double ms : {none.shadow_maps_ms, none.geometry_ms, none.shading_ms, none.encoding_ms, none.clear_ms}) {
      EXPECT_EQ(ms, 0.0) << what << " (untimed)";
    }
    EXPECT_EQ(none.shaded_pixels, 0) << what << " (untimed)";
  };
  expect_drawn({true, false, false, false, false}, "constructed");

  FrameOptions frame = ViewerFrameOptions(*scene);
  const auto frames_equal = [&](const std::string& what) {
    const ImageF expected = untimed.RenderLinearFrame(scene->camera, scene->proj_from_world, frame);
    const ImageF actual = timed.RenderLinearFrame(scene->camera, scene->proj_from_world, frame);
    EXPECT_EQ(actual.values(), expected.values()) << what;
  };
  frames_equal("first frame");
  expect_drawn({true, true, true, false}, "first frame");
  frame.viewer_position += Vec3d(0.05, -0.02, 0.0);
  frames_equal("viewer moved");
  EXPECT_TRUE(timed.LastFrameReusedPart());
  expect_drawn({true, false, true, false}, "viewer moved");
  // Encoded in the shading pass, into a buffer (RendererOptions::write_frames_to_buffer).
  EXPECT_EQ(timed.RenderEncodedFrame(scene->camera, scene->proj_from_world, frame, 1.0).values(),
            untimed.RenderEncodedFrame(scene->camera, scene->proj_from_world, frame, 1.0).values());
  expect_drawn({true, false, true, false}, "encoded, the view kept");

  PinholeCamera distorted = scene->camera;
  distorted.distortion.k1 = -0.08;
  const Image16 drive = timed.RenderEncodedFrame(distorted, scene->proj_from_world, frame, 1.0);
  EXPECT_EQ(drive.values(), untimed.RenderEncodedFrame(distorted, scene->proj_from_world, frame, 1.0).values());
  expect_drawn({true, true, true, true}, "a distorted lens, another view");
  const ImageF linear = timed.RenderLinearFrame(scene->camera, scene->proj_from_world, frame);
  timed.EncodeFrame(linear, scene->camera, 1.0, frame.response);
  // The encoding pass writes every pixel: no target cleared.
  expect_drawn({true, false, false, true, false}, "EncodeFrame");
  EXPECT_EQ(timed.RenderAlbedo(scene->camera, scene->proj_from_world).values(),
            untimed.RenderAlbedo(scene->camera, scene->proj_from_world).values());
  expect_drawn({true, true, false, false}, "bare render");

  std::vector<VirtualLight> lights = scene->appearance.lights;
  lights[0].intensity *= 0.5;
  timed.SetLights(lights);
  untimed.SetLights(lights);
  expect_drawn({false, true, false, false}, "a light dimmed (its map kept)");
  lights[0].position += Vec3d(0.1, 0.0, 0.0);
  timed.SetLights(lights);
  untimed.SetLights(lights);
  expect_drawn({true, true, false, false}, "a light moved");
  frames_equal("a light moved");
  expect_drawn({true, false, true, false}, "the frame after: its S shaded anew from the kept geometry");
}

// A renderer whose lights are replaced (SetLights) draws the frames of a renderer made with
// the new lights, through more lights, lights dimmed and coloured (their shadow maps and the
// kept part kept), a moved light and none, with its kept part shaded anew after each change
// that moves a light and reused again once the viewer alone moves.
TEST(ProjectorRenderer, SetLightsDrawsTheFramesOfARendererMadeWithThoseLights) {
  Context();
  const auto scene = LoadScene("vase_2proj.json");
  ASSERT_EQ(scene->appearance.lights.size(), 1u);
  RendererOptions options_renderer;
  options_renderer.cached_views = 1;
  options_renderer.shadow_map_size = 1024;
  ProjectorRenderer renderer(scene->meshes, scene->reflectance, scene->appearance, options_renderer);

  const VirtualLight original = scene->appearance.lights[0];
  VirtualLight moved = original;
  moved.position = original.position + Vec3d(0.6, -0.4, 0.1);
  const std::vector<VirtualLight> more = TwoMoreLights();
  VirtualLight dimmed = moved;
  dimmed.intensity = moved.intensity.cwiseProduct(Vec3d(0.5, 0.3, 0.4));
  Box3d bounds;
  for (const TriangleMesh& mesh : scene->meshes) bounds.extend(mesh.Bounds());
  VirtualLight among = original;  // beside the vase's neck: a cube map
  among.position = bounds.center() + Vec3d(0.1, -0.1, 0.12);
  among.intensity = 0.05 * original.intensity;
  ASSERT_TRUE(ShadowMapIsCube(bounds, among));
  // Where the moved light is, a spot aimed at the vase, its cone narrower than the one about
  // the scene's bounding sphere: its map a view of its own cone, in float depth.
  const double scene_cone_deg =
      std::asin(0.5 * bounds.sizes().norm() / (moved.position - bounds.center()).norm()) * 180 / M_PI;
  VirtualLight spot = moved;
  spot.type = VirtualLight::Type::kSpot;
  spot.direction = (bounds.center() - spot.position).normalized();
  spot.inner_cone_deg = 0.3 * scene_cone_deg;
  spot.outer_cone_deg = 0.6 * scene_cone_deg;
  VirtualLight narrowed = spot;
  narrowed.outer_cone_deg = 0.45 * scene_cone_deg;
  ASSERT_LT(ShadowTexelWidth(bounds, narrowed, 1024), ShadowTexelWidth(bounds, spot, 1024));
  ASSERT_LT(ShadowTexelWidth(bounds, spot, 1024), ShadowTexelWidth(bounds, moved, 1024));  // its own cone, not the scene's
  VirtualLight brightened = moved;
  brightened.intensity = 1.6 * moved.intensity;
  // keeps_part: the lights changed only their intensities, so the kept part holds.
  struct Change {
    const char* what;
    std::vector<VirtualLight> lights;
    bool keeps_part;
  };
  const std::vector<Change> changes = {{"three lights", {moved, more[0], more[1]}, false},
                                       {"three lights, dimmed and coloured", {dimmed, more[0], more[1]}, true},
                                       {"the light moved", {moved}, false},
                                       {"the light brighter", {brightened}, true},
                                       {"the light a spot", {spot}, false},
                                       {"the spot narrowed", {narrowed}, false},
                                       {"the light moved", {moved}, false},
                                       {"the light moved among the objects", {among}, false},
                                       {"no lights", {}, false},
                                       {"the project's light", {original}, false}};

  FrameOptions options = ViewerFrameOptions(*scene);
  const ImageF before = renderer.RenderLinearFrame(scene->camera, scene->proj_from_world, options);
  ImageF previous = before;
  for (const auto& [what, lights, keeps_part] : changes) {
    renderer.SetLights(lights);
    ResolvedAppearance appearance = scene->appearance;
    appearance.lights = lights;
    ProjectorRenderer fresh(scene->meshes, scene->reflectance, appearance, options_renderer);
    for (int k = 0; k < 2; ++k) {
      options.viewer_position = scene->project.viewers[0].position + Vec3d(0.0, 0.03 * k, 0.0);
      const ImageF expected = fresh.RenderLinearFrame(scene->camera, scene->proj_from_world, options);
      const ImageF actual = renderer.RenderLinearFrame(scene->camera, scene->proj_from_world, options);
      EXPECT_EQ(renderer.LastFrameReusedPart(), k == 1 || keeps_part) << what << ", frame " << k;
      double peak = 0, worst = 0, change = 0;
      for (float v : expected.values()) peak = std::max(peak, double(v));
      ASSERT_GT(peak, 0.0) << what;
      for (size_t i = 0; i < actual.values().size(); ++i) {
        worst = std::max(worst, std::abs(double(actual.values()[i]) - expected.values()[i]));
        if (k == 0) change = std::max(change, std::abs(double(actual.values()[i]) - previous.values()[i]));
      }
      EXPECT_LE(worst, 1e-6 * peak) << what << ", frame " << k;
      if (k == 0) {
        EXPECT_GT(change, 0.05 * peak) << what << ": the frame should differ from the previous lights'";
        previous = actual;
      }
    }
    for (size_t l = 0; l < lights.size(); ++l) {
      EXPECT_EQ(renderer.ShadowMapSize(l), fresh.ShadowMapSize(l)) << what;
      ASSERT_EQ(renderer.ShadowMapFaces(l), fresh.ShadowMapFaces(l)) << what;
      for (int face = 0; face < renderer.ShadowMapFaces(l); ++face) {
        EXPECT_TRUE(renderer.ShadowClipFromWorld(l, face).isApprox(fresh.ShadowClipFromWorld(l, face))) << what;
      }
    }
  }
  // Back to the project's light: the first frame again.
  options.viewer_position = scene->project.viewers[0].position;
  const ImageF again = renderer.RenderLinearFrame(scene->camera, scene->proj_from_world, options);
  double worst = 0;
  for (size_t i = 0; i < again.values().size(); ++i) {
    worst = std::max(worst, std::abs(double(again.values()[i]) - before.values()[i]));
  }
  EXPECT_LE(worst, 1e-6);
  std::vector<VirtualLight> five(5, original);
  EXPECT_THROW(renderer.SetLights(five), CheckError);
}

// Lights that move among others (SetLights) have their own factors shaded anew at a kept
// view's next frame, the others' kept: the frames equal frames shaded from scratch, through
// one light moving, two, a light dimming (none shaded), a light's shadows turned off, a spot
// turned (a type's change), views taking turns (each part shades what moved since its last
// frame), every light moving (all shaded) and a new theta_max (all shaded).
TEST(ProjectorRenderer, AKeptPartShadesOnlyTheLightsThatMoved) {
  Context();
  auto scene = LoadScene("vase_2proj.json");
  for (const VirtualLight& light : TwoMoreLights()) scene->appearance.lights.push_back(light);
  VirtualLight fourth = scene->appearance.lights[0];  // a second shadowed point light
  fourth.position = fourth.position + Vec3d(-0.5, 0.3, 0.2);
  fourth.intensity *= 0.4;
  scene->appearance.lights.push_back(fourth);
  std::vector<VirtualLight> lights = scene->appearance.lights;
  ASSERT_EQ(lights.size(), 4u);
  KeptAndScratch renderers(*scene, 2);
  ProjectorRenderer& kept = renderers.kept;
  ProjectorRenderer& scratch = renderers.scratch;
  Projector second = scene->project.projectors[1];
  second.Resize(scene->camera.width);

  // Each step changes the lights (or not), then draws `view` (0: the first projector, 1: the
  // second), whose frame shades `shaded`.
  struct Step {
    const char* what;
    int view;
    unsigned shaded;
  };
  const std::vector<Step> steps = {{"first frame", 0, 0b1111},
                                   {"second view's first frame", 1, 0b1111},
                                   {"viewer moved", 0, 0},
                                   {"light 1 turned", 0, 0b0010},
                                   {"viewer moved", 0, 0},
                                   {"lights 0 and 3 moved", 0, 0b1001},
                                   {"second view: all that moved since its last frame", 1, 0b1011},
                                   {"light 2 dimmed", 0, 0},
                                   {"light 3's shadows off", 0, 0b1000},
                                   {"light 0 a spot", 0, 0b0001},
                                   {"every light moved", 0, 0b1111},
                                   {"viewer moved", 0, 0},
                                   {"theta_max changed", 0, 0b1111}};
  FrameOptions options = ViewerFrameOptions(*scene);
  double worst = 0;
  for (size_t k = 0; k < steps.size(); ++k) {
    const std::string what = steps[k].what;
    if (what == "light 1 turned") lights[1].direction = Vec3d(-0.2, 0.7, -0.7).normalized();
    if (what == "lights 0 and 3 moved") {
      lights[0].position += Vec3d(0.2, 0.1, 0.05);
      lights[3].position += Vec3d(-0.1, 0.2, 0.0);
    }
    if (what == "light 2 dimmed") lights[2].intensity *= 0.5;
    if (what == "light 3's shadows off") lights[3].shadows = false;
    if (what == "light 0 a spot") {
      lights[0].type = VirtualLight::Type::kSpot;
      lights[0].direction = (Vec3d(0.0, 0.0, 0.15) - lights[0].position).normalized();
      lights[0].inner_cone_deg = 10;
      lights[0].outer_cone_deg = 20;
    }
    if (what == "every light moved") {
      for (VirtualLight& light : lights) light.position += Vec3d(0.05, -0.05, 0.02);
      lights[1].direction = Vec3d(0.3, 0.5, -0.8).normalized();
    }
    if (what == "theta_max changed") options.theta_max_deg = 55;
    if (what.find("turned") != std::string::npos || what.find("moved") != std::string::npos ||
        what.find("light") == 0 || what.find("every") == 0) {
      kept.SetLights(lights);
      scratch.SetLights(lights);
    }
    options.viewer_position = scene->project.viewers[0].position + Vec3d(0.02 * k, -0.01 * k, 0.0);
    const PinholeCamera& camera = steps[k].view == 1 ? *second.intrinsics : scene->camera;
    const Rigid3d& pose = steps[k].view == 1 ? *second.proj_from_world : scene->proj_from_world;
    const ImageF expected = scratch.RenderLinearFrame(camera, pose, options);
    const ImageF actual = kept.RenderLinearFrame(camera, pose, options);
    EXPECT_EQ(kept.LastFrameShadedLights(), steps[k].shaded) << k << ": " << what;
    EXPECT_EQ(kept.LastFrameReusedPart(), steps[k].shaded == 0) << k << ": " << what;
    EXPECT_EQ(scratch.LastFrameShadedLights(), 0b1111u);
    double peak = 0;
    for (float v : expected.values()) peak = std::max(peak, double(v));
    ASSERT_GT(peak, 0.0);
    double step_worst = 0;
    for (size_t i = 0; i < actual.values().size(); ++i) {
      step_worst = std::max(step_worst, std::abs(double(actual.values()[i]) - expected.values()[i]) / peak);
    }
    EXPECT_LE(step_worst, 1e-6) << k << ": " << what;
    worst = std::max(worst, step_worst);
  }
  std::printf("kept part with lights moving vs shaded from scratch: largest difference %.2g of the peak\n", worst);
}

// The material table holds 16384 materials over all meshes; more is a CheckError.
TEST(ProjectorRenderer, MoreMaterialsThanTheTableHoldsIsACheckError) {
  Context();
  auto scene = SplitByMaterial(LoadScene("wall_occluder_2proj.json"), {0.8, 0.45}, 16384 - 2);
  EXPECT_NO_THROW(ProjectorRenderer(scene->meshes, scene->reflectance, scene->appearance));
  scene = SplitByMaterial(LoadScene("wall_occluder_2proj.json"), {0.8, 0.45}, 16384 - 1);
  EXPECT_THROW(ProjectorRenderer(scene->meshes, scene->reflectance, scene->appearance), CheckError);
}

// ShadowTexelWidth against the light's clip transform the renderer draws its map with: the
// world step at the scene's centre, across the light's view, that moves the point by one
// texel (2 / size in normalised device coordinates); a point light (the vase's, and one
// moved near the wall) and a directional one (the palace's). The normal offset is 3 texels.
TEST(ProjectorRenderer, ShadowTexelWidthIsATexelOfTheMapAtTheSceneCentre) {
  Context();
  for (const char* example : {"vase_2proj.json", "wall_occluder_2proj.json", "palace_3proj.json"}) {
    const auto scene = LoadScene(example);
    ResolvedAppearance appearance = scene->appearance;
    ASSERT_EQ(appearance.lights.size(), 1u) << example;
    Box3d bounds;
    for (const TriangleMesh& mesh : scene->meshes) bounds.extend(mesh.Bounds());
    const Vec3d centre = bounds.center();
    if (std::string(example) == "wall_occluder_2proj.json") {
      // Just outside the bounding sphere: the cone's half angle near its limit.
      appearance.lights[0].position = centre + 0.6 * bounds.sizes().norm() * Vec3d(0.3, -0.9, 0.3).normalized();
    }
    RendererOptions options;
    options.shadow_map_size = 512;
    const ProjectorRenderer renderer(scene->meshes, scene->reflectance, appearance, options);
    const VirtualLight& light = appearance.lights[0];
    const Vec3d view = light.type == VirtualLight::Type::kPoint ? (centre - light.position).normalized()
                                                                : light.direction.normalized();
    const Vec3d across = view.cross(Vec3d(0.3, 0.4, 0.5)).normalized();
    const Mat4d clip_from_world = renderer.ShadowClipFromWorld(0);
    const auto ndc = [&](const Vec3d& p) {
      const Vec4d clip = clip_from_world * p.homogeneous();
      return Vec2d(clip.head<2>() / clip.w());
    };
    const double step = 1e-4 * bounds.sizes().norm();
    const double texel = step * (2.0 / 512) / (ndc(centre + step * across) - ndc(centre)).norm();
    EXPECT_NEAR(ShadowTexelWidth(bounds, light, 512) / texel, 1.0, 1e-3) << example;
    EXPECT_NEAR(ShadowEdgeWidth(bounds, light, 512) / texel, 2.0, 2e-3) << example;
    EXPECT_NEAR(renderer.ShadowNormalOffset(0, centre) / texel, 3.0, 3e-3) << example;
    EXPECT_EQ(ShadowMapSizeForEdgeWidth(bounds, light, ShadowEdgeWidth(bounds, light, 512)), 512) << example;
  }
}

// A cube map's faces: every direction from the light lands on the face with the largest clip
// w inside the face's 90 degrees (the guard band of 2 texels per side left over), in front of
// the near plane and short of the far one for the scene's corners; a texel along each face's
// axis at the bounding radius is ShadowTexelWidth.
TEST(ProjectorRenderer, CubeShadowMapFacesCoverEveryDirectionWithAGuardBand) {
  Context();
  const auto scene = VasesOnAFloor();
  Box3d bounds;
  for (const TriangleMesh& mesh : scene->meshes) bounds.extend(mesh.Bounds());
  const double radius = 0.5 * bounds.sizes().norm();
  ResolvedAppearance appearance = scene->appearance;
  const VirtualLight light = LampAmongTheVases();
  appearance.lights = {light};
  ASSERT_TRUE(ShadowMapIsCube(bounds, light));
  RendererOptions options;
  options.shadow_map_size = 256;
  const ProjectorRenderer renderer(scene->meshes, scene->reflectance, appearance, options);
  ASSERT_EQ(renderer.ShadowMapFaces(0), 6);
  const double inner = (256.0 - 4) / 256;  // the faces' 90 degrees in NDC
  std::vector<Vec3d> directions;
  for (int i = 0; i < 2000; ++i) {
    // A spiral over the sphere, and the face diagonals and axes.
    const double z = 1 - 2 * (i + 0.5) / 2000, phi = i * 2.399963229728653;
    directions.push_back(Vec3d(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z));
  }
  for (int c = 0; c < 8; ++c) directions.push_back(Vec3d(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1).normalized());
  for (int a = 0; a < 6; ++a) directions.push_back((a % 2 ? -1.0 : 1.0) * Vec3d::Unit(a / 2));
  std::vector<int> per_face(6, 0);
  for (const Vec3d& direction : directions) {
    const int best = ShadowFaceOf(renderer, 0, light.position + direction);
    const double best_w = (renderer.ShadowClipFromWorld(0, best) * (light.position + direction).homogeneous()).w();
    ++per_face[best];
    const Vec3d point = light.position + 0.5 * radius * direction;
    const Vec4d clip = renderer.ShadowClipFromWorld(0, best) * point.homogeneous();
    EXPECT_LE((clip.head<2>() / clip.w()).cwiseAbs().maxCoeff(), inner + 1e-9) << direction.transpose();
    EXPECT_NEAR(best_w, direction.cwiseAbs().maxCoeff(), 1e-12);  // clip w: the distance along the face's axis
  }
  for (int face = 0; face < 6; ++face) EXPECT_GT(per_face[face], 250) << face;
  for (int c = 0; c < 8; ++c) {
    const Vec3d corner = bounds.corner(static_cast<Box3d::CornerType>(c));
    for (int face = 0; face < 6; ++face) {
      const Vec4d clip = renderer.ShadowClipFromWorld(0, face) * corner.homogeneous();
      if (clip.w() < (corner - light.position).cwiseAbs().maxCoeff() - 1e-12) continue;  // not its face
      EXPECT_LT(std::abs(clip.z() / clip.w()), 1.0) << c;
    }
  }
  for (int face = 0; face < 6; ++face) {
    const Vec3d axis = (face % 2 ? -1.0 : 1.0) * Vec3d::Unit(face / 2);
    const Vec3d at = light.position + radius * axis, across = axis.cross(Vec3d(0.3, 0.4, 0.5)).normalized();
    const auto ndc = [&](const Vec3d& p) {
      const Vec4d clip = renderer.ShadowClipFromWorld(0, face) * p.homogeneous();
      return Vec2d(clip.head<2>() / clip.w());
    };
    const double step = 1e-4 * radius;
    const double texel = step * (2.0 / 256) / (ndc(at + step * across) - ndc(at)).norm();
    EXPECT_NEAR(ShadowTexelWidth(bounds, light, 256) / texel, 1.0, 1e-3) << face;
  }
  for (int face = 0; face < 6; ++face) {  // 3 texels at the radius, half as much at half of it
    const Vec3d axis = (face % 2 ? -1.0 : 1.0) * Vec3d::Unit(face / 2);
    const double texel = ShadowTexelWidth(bounds, light, 256);
    EXPECT_NEAR(renderer.ShadowNormalOffset(0, light.position + radius * axis), 3 * texel, 1e-12);
    const Vec3d halfway = light.position + 0.5 * radius * (axis + 0.3 * axis.cross(Vec3d(1, 2, 3)));
    EXPECT_NEAR(renderer.ShadowNormalOffset(0, halfway), 1.5 * texel, 1e-12);
  }
  for (const int size : {256, 2013, 8}) {
    EXPECT_EQ(ShadowMapSizeForEdgeWidth(bounds, light, ShadowEdgeWidth(bounds, light, size)), size) << size;
  }
}

// The shadow maps' depth steps (16-bit for one view, float for a cube map: renderer.cc's
// formats) against the normal offset (3 texels) of the finest map (8192², the smallest
// offset), where a step is widest: the far side of the depth range along the light's view
// through the scene's centre (for a cube map, the farthest corner of the bounds). Rounding
// to a step then moves a depth by at most a quarter of the offset: the offset, not the
// format, decides acne.
TEST(ProjectorRenderer, ShadowDepthStepsAreFarBelowTheNormalOffset) {
  Context();
  struct Case {
    std::unique_ptr<TestScene> scene;
    std::string what;
    double radii_from_centre;  // > 0: the light moved to this many bounding radii from the centre
  };
  std::vector<Case> cases;
  cases.push_back({LoadScene("palace_3proj.json"), "palace, directional", 0});
  cases.push_back({LoadScene("vase_2proj.json"), "vase, point", 0});
  cases.push_back({LoadScene("wall_occluder_2proj.json"), "wall, point", 0});
  cases.push_back({LoadScene("wall_occluder_2proj.json"), "wall, the widest cone", 1.001 / std::sin(M_PI / 3)});
  cases.push_back({VasesOnAFloor(), "vases on a floor, a cube map", 0});
  for (const Case& c : cases) {
    Box3d bounds;
    for (const TriangleMesh& mesh : c.scene->meshes) bounds.extend(mesh.Bounds());
    const Vec3d centre = bounds.center();
    const double radius = 0.5 * bounds.sizes().norm();
    ResolvedAppearance appearance = c.scene->appearance;
    if (appearance.lights.empty()) appearance.lights.emplace_back();
    VirtualLight& light = appearance.lights[0];
    if (c.what.find("cube") != std::string::npos) light = LampAmongTheVases();
    if (c.radii_from_centre > 0) {
      light.position = centre + c.radii_from_centre * radius * (light.position - centre).normalized();
    }
    light.shadows = true;
    RendererOptions options;  // the depth range does not depend on the size: a small map
    options.shadow_map_size = 256;
    const ProjectorRenderer renderer(c.scene->meshes, c.scene->reflectance, appearance, options);
    const bool cube = renderer.ShadowMapFaces(0) == 6;
    ASSERT_EQ(cube, c.what.find("cube") != std::string::npos) << c.what;
    Vec3d far_point, towards_light;
    if (light.type == VirtualLight::Type::kDirectional) {
      towards_light = -light.direction.normalized();
      far_point = centre - radius * towards_light;
    } else if (!cube) {
      towards_light = (light.position - centre).normalized();
      far_point = centre - radius * towards_light;
    } else {
      far_point = centre;
      for (int k = 0; k < 8; ++k) {
        const Vec3d corner = bounds.corner(static_cast<Box3d::CornerType>(k));
        if ((corner - light.position).norm() > (far_point - light.position).norm()) far_point = corner;
      }
      towards_light = (light.position - far_point).normalized();
    }
    const int face = ShadowFaceOf(renderer, 0, far_point);
    const auto window_depth = [&](const Vec3d& p) {
      const Vec4d clip = renderer.ShadowClipFromWorld(0, face) * p.homogeneous();
      return 0.5 * clip.z() / clip.w() + 0.5;
    };
    const double step = 1e-4 * radius;
    const double depth_per_metre = (window_depth(far_point) - window_depth(far_point + step * towards_light)) / step;
    const double quantum = cube ? std::ldexp(1.0, -23) : 1.0 / 65535;
    const double offset = renderer.ShadowNormalOffset(0, far_point) * ShadowTexelWidth(bounds, light, 8192) /
                          ShadowTexelWidth(bounds, light, 256);  // 3 texels of an 8192² map there
    const double ratio = quantum / depth_per_metre / offset;
    std::printf("%s: a depth step at the far side is %.4f of the normal offset\n", c.what.c_str(), ratio);
    EXPECT_GT(depth_per_metre, 0.0) << c.what;
    EXPECT_LT(ratio, 0.5) << c.what;
  }
}

// The filtered shadow edge measured in a frame: wall_occluder's box floating 0.25 m above the
// floor, a directional light slanting along x (its map's columns along the world's y, so the
// shadow's edges along x run along the map's rows), a coarse 64² map, the projector looking
// straight down (a pixel 0.75 cm on the floor, a texel about 2 cm). Across each edge, down
// the columns that see the floor beside the box, visibility (the frame with shadows over the
// frame without) goes from 0 to 1 over ShadowEdgeWidth: the last pixel still dark and the
// first fully lit lie between that width and that width plus two pixels apart. With either
// filter: the tent's edge 2 texels wide, the bilinear tap's 1.
TEST(ProjectorRenderer, ShadowEdgeIsShadowEdgeWidthWideInTheFrame) {
  Context();
  TriangleMesh box = WallOccluderPart("checker");  // x -0.1..0.1, y -0.4..-0.2, z 0..0.3
  box.Transform(Rigid3d(Mat3d::Identity(), Vec3d(0, 0.3, 0.25)));
  const auto scene = FloorScene({box}, SmallCamera(200), LookAt(Vec3d(0, 0, 1.5), Vec3d::Zero(), Vec3d::UnitY()));
  Box3d bounds;
  for (const TriangleMesh& mesh : scene->meshes) bounds.extend(mesh.Bounds());
  VirtualLight light;
  light.type = VirtualLight::Type::kDirectional;
  light.direction = Vec3d(0.5, 0, -1);
  light.intensity = Vec3d::Ones();
  for (const ShadowFilter filter : {ShadowFilter::kTent, ShadowFilter::kBilinear}) {
    const LightVisibility rendered = RenderLightVisibility(*scene, light, 64, nullptr, filter);
    const Coverage& coverage = rendered.coverage;
    const double edge = ShadowEdgeWidth(bounds, light, 64, filter);
    std::vector<double> widths;
    double pixel = 0;
    for (int x = 0; x < scene->camera.width; ++x) {
      // The column's floor points and visibilities, rows in order of the world's y.
      std::vector<std::pair<double, double>> y_and_visibility;
      for (int y = 0; y < scene->camera.height; ++y) {
        const size_t i = coverage.Index(x, y);
        if (!coverage.lit[i] || coverage.object_id[i] != 0 || std::isnan(rendered.visibility.at(x, y))) continue;
        const Vec3f p = coverage.point_in_world[i];
        if (p.x() < 0.17 || p.x() > 0.33) continue;  // beside the box, inside its shadow's x extent
        y_and_visibility.push_back({p.y(), rendered.visibility.at(x, y)});
      }
      std::sort(y_and_visibility.begin(), y_and_visibility.end());
      for (size_t k = 1; k + 1 < y_and_visibility.size(); ++k) {
        pixel = std::max(pixel, y_and_visibility[k].first - y_and_visibility[k - 1].first);
      }
      // Each edge: from the last dark point to the first lit one beyond it, both ways.
      for (const double side : {-1.0, 1.0}) {
        std::optional<double> dark, lit;
        for (const auto& [y, v] : y_and_visibility) {
          if (side * y < 0) continue;
          if (v < 0.005 && (!dark || side * y > side * *dark)) dark = y;
        }
        if (!dark) continue;
        for (const auto& [y, v] : y_and_visibility) {
          if (side * y > side * *dark && v > 0.995 && (!lit || side * y < side * *lit)) lit = y;
        }
        if (lit) widths.push_back(std::abs(*lit - *dark));
      }
    }
    ASSERT_GE(widths.size(), 20u);
    std::sort(widths.begin(), widths.end());
    const double median = widths[widths.size() / 2];
    std::printf("shadow edge, %s filter: %zu crossings, %.4f m median from dark to lit (ShadowEdgeWidth %.4f m, pixel %.4f m)\n",
                ShadowFilterName(filter).c_str(), widths.size(), median, edge, pixel);
    EXPECT_GE(median, edge - 0.1 * pixel) << ShadowFilterName(filter);
    EXPECT_LE(median, edge + 2 * pixel) << ShadowFilterName(filter);
  }
}

// A directional light's map frames the scene's bounds tightly: every corner of the bounds
// lands inside the map and the farthest on its edge; its depth range holds them too.
TEST(ProjectorRenderer, DirectionalShadowMapFramesTheBounds) {
  Context();
  const auto scene = LoadScene("palace_3proj.json");
  ASSERT_EQ(scene->appearance.lights.at(0).type, VirtualLight::Type::kDirectional);
  RendererOptions options;
  options.shadow_map_size = 256;
  const ProjectorRenderer renderer(scene->meshes, scene->reflectance, scene->appearance, options);
  Box3d bounds;
  for (const TriangleMesh& mesh : scene->meshes) bounds.extend(mesh.Bounds());
  double farthest = 0;
  for (int c = 0; c < 8; ++c) {
    const Vec4d clip = renderer.ShadowClipFromWorld(0) * bounds.corner(static_cast<Box3d::CornerType>(c)).homogeneous();
    const Vec3d ndc = clip.head<3>() / clip.w();
    EXPECT_LE(ndc.head<2>().cwiseAbs().maxCoeff(), 1.0 + 1e-9) << c;
    EXPECT_LT(std::abs(ndc.z()), 1.0) << c;
    farthest = std::max(farthest, ndc.head<2>().cwiseAbs().maxCoeff());
  }
  EXPECT_NEAR(farthest, 1.0, 1e-9);
}

// The directional map's square is the smallest that holds the bounds' corners, the view
// turned about the light to make it so. A cube seen along its body diagonal is a regular
// hexagon (circumradius R = sqrt(8/3) for the cube [-1, 1]^3), and the smallest square
// about a regular hexagon has the side R (sqrt 6 + sqrt 2) / 2 (its sides 15 degrees from
// the line through two opposite corners); a square along that line has the side 2 R. A box seen along an
// axis keeps its own square. The half side is 1 / the clip transform's x scale.
TEST(ProjectorRenderer, DirectionalShadowMapIsTheSmallestSquare) {
  Context();
  TriangleMesh spans_the_cube;  // one triangle whose bounds are [-1, 1]^3
  spans_the_cube.positions = {Vec3f(-1, -1, -1), Vec3f(1, -1, 1), Vec3f(1, 1, 1)};
  spans_the_cube.triangles = {Vec3i(0, 1, 2)};
  spans_the_cube.material_ids = {0};
  spans_the_cube.material_names = {"default"};
  const auto half_side = [&](const Vec3d& direction) {
    ResolvedAppearance appearance;
    appearance.materials = {{ResolvedMaterial()}};
    VirtualLight light;
    light.type = VirtualLight::Type::kDirectional;
    light.direction = direction;
    light.shadows = true;
    appearance.lights = {light};
    RendererOptions options;
    options.shadow_map_size = 64;
    const ProjectorRenderer renderer({spans_the_cube}, {0.8}, appearance, options);
    return 1.0 / renderer.ShadowClipFromWorld(0).row(0).head<3>().norm();
  };
  const double circumradius = std::sqrt(8.0 / 3.0);
  EXPECT_NEAR(half_side(Vec3d(-1, -1, -1)), 0.5 * circumradius * (std::sqrt(6.0) + std::sqrt(2.0)) / 2, 1e-9);
  EXPECT_NEAR(half_side(Vec3d(1, -1, -1)), 0.5 * circumradius * (std::sqrt(6.0) + std::sqrt(2.0)) / 2, 1e-9);
  EXPECT_NEAR(half_side(Vec3d(0, 0, -1)), 1.0, 1e-12);
  EXPECT_NEAR(half_side(Vec3d(1, 0, 0)), 1.0, 1e-12);
  // Seen along (1, 1, 0) from the side: a rectangle 2 sqrt 2 wide and 2 high, its square
  // 2 sqrt 2 whichever way it turns (a turn would only widen it).
  EXPECT_NEAR(half_side(Vec3d(1, 1, 0)), std::sqrt(2.0), 1e-9);
}

// A point light among the objects, where no single view from the light frames the scene:
// the frame's shadows against shadow rays (Embree, an independent path) from the coverage
// points to the light. Low among the vases on the floor (their shadows fall all round it), at
// the scene's centre, and in the wall scene in the gap between the wall and the box and low
// in front of the box. The renderer's visibility is the frame with shadows over the frame
// without (no ambient light, no specular reflection: the ratio is LightFactor's visibility).
TEST(ProjectorRenderer, PointLightAmongTheObjectsShadowsAsShadowRaysSay) {
  Context();
  struct Case {
    std::unique_ptr<TestScene> scene;
    Vec3d light_position;
    size_t min_in_shadow;
  };
  std::vector<Case> cases;
  cases.push_back({VasesOnAFloor(), LampAmongTheVases().position, 500});
  cases.push_back({VasesOnAFloor(), Vec3d(0, 0, 0.16), 500});  // the bounds' centre
  cases.push_back({LoadScene("wall_occluder_2proj.json"), Vec3d(0.0, -0.185, 0.35), 0});  // the bounds' centre
  cases.push_back({LoadScene("wall_occluder_2proj.json"), Vec3d(0.0, -0.1, 0.5), 0});
  cases.push_back({LoadScene("wall_occluder_2proj.json"), Vec3d(0.25, -0.6, 0.15), 1000});
  for (const Case& c : cases) {
    const TestScene& scene = *c.scene;
    Box3d bounds;
    for (const TriangleMesh& mesh : scene.meshes) bounds.extend(mesh.Bounds());
    VirtualLight light;
    light.type = VirtualLight::Type::kPoint;
    light.position = c.light_position;
    light.intensity = Vec3d::Ones();
    light.shadows = true;
    ASSERT_TRUE(ShadowMapIsCube(bounds, light)) << light.position.transpose();
    const LightVisibility rendered = RenderLightVisibility(scene, light, 1024);
    EXPECT_EQ(rendered.faces, 6);
    const Coverage& coverage = rendered.coverage;
    size_t counted = 0, agree = 0, in_shadow = 0;
    for (int y = 0; y < scene.camera.height; ++y) {
      for (int x = 0; x < scene.camera.width; ++x) {
        const size_t i = coverage.Index(x, y);
        if (!coverage.lit[i] || std::isnan(rendered.visibility.at(x, y))) continue;
        const Vec3d point = coverage.point_in_world[i].cast<double>();
        const Vec3d normal = coverage.normal_in_world[i].cast<double>();
        if (normal.dot((light.position - point).normalized()) < 0.05) continue;  // grazing light
        Ray ray;
        ray.origin = (point + 1e-5 * normal).cast<float>();
        ray.direction = (light.position - point).cast<float>();
        ray.t_far = 1.0f - 1e-5f;
        const double by_ray = scene.caster.Occluded(ray) ? 0.0 : 1.0;
        ++counted;
        in_shadow += by_ray == 0.0;
        agree += std::abs(rendered.visibility.at(x, y) - by_ray) < 0.5;
      }
    }
    const double share = double(agree) / counted;
    std::printf("light at (%.3f, %.3f, %.3f): %.2f%% of %zu lit pixels agree with the shadow rays (%zu in shadow)\n",
                light.position.x(), light.position.y(), light.position.z(), 100 * share, counted, in_shadow);
    EXPECT_GT(counted, 1000u);
    EXPECT_GE(in_shadow, c.min_in_shadow);
    EXPECT_GE(share, 0.99) << light.position.transpose();
  }
}

// A spot light's shadows as shadow rays say, where its cone reaches (RenderLightVisibility
// leaves the rest out): among the vases (its map one view of its own cone, float depth from
// 1e-3 of the far depth), wide among them (a cube map: the whole view in its cone), and
// outside the bounds aimed at part of the scene (one view of its cone, finer than the point
// light's view of the whole scene from there).
TEST(ProjectorRenderer, SpotLightShadowsAsShadowRaysSay) {
  Context();
  const auto scene = VasesOnAFloor();
  Box3d bounds;
  for (const TriangleMesh& mesh : scene->meshes) bounds.extend(mesh.Bounds());
  VirtualLight outside = SpotOverTheVases(14);
  outside.position = Vec3d(-1.2, -0.6, 0.9);
  outside.direction = (Vec3d(-0.1, 0.0, 0.0) - outside.position).normalized();
  outside.inner_cone_deg = 8;
  VirtualLight down = SpotOverTheVases(75);
  down.direction = -Vec3d::UnitZ();
  // The cube map's faces that see some of the cone, by hand: the wide spot's axis is about
  // (0.69, 0.23, -0.69), 133.5 degrees from the -x and +z faces' axes, more than the 75
  // degrees of the cone and the 54.8 of a face's corner (a 1024² face with its guard band):
  // 4 faces; aimed down, only the +z face sees none of it.
  const std::vector<std::pair<VirtualLight, int>> spots = {
      {SpotOverTheVases(35), 1}, {SpotOverTheVases(75), 4}, {down, 5}, {outside, 1}};
  for (const auto& [spot, faces_drawn] : spots) {
    const bool cube = spot.outer_cone_deg > 60;
    EXPECT_EQ(ShadowMapIsCube(bounds, spot), cube) << spot.outer_cone_deg;
    VirtualLight point = spot;
    point.type = VirtualLight::Type::kPoint;
    if (!cube) {  // the spot's own cone: a texel of it narrower than the point light's
      EXPECT_NEAR(ShadowTexelWidth(bounds, spot, 1024) * 1024,
                  2 * std::max((spot.position - bounds.center()).norm(), 0.5 * bounds.sizes().norm()) *
                      std::tan(spot.outer_cone_deg * M_PI / 180),
                  1e-12);
      EXPECT_LT(ShadowTexelWidth(bounds, spot, 1024), ShadowTexelWidth(bounds, point, 1024));
    }
    int drawn = 0;
    const LightVisibility rendered =
        RenderLightVisibility(*scene, spot, 1024, [&](const ProjectorRenderer& renderer, const Coverage&) {
          drawn = renderer.ShadowMapFacesDrawn(0);
        });
    EXPECT_EQ(rendered.faces, cube ? 6 : 1);
    EXPECT_EQ(drawn, faces_drawn) << spot.direction.transpose();
    const Coverage& coverage = rendered.coverage;
    size_t counted = 0, agree = 0, in_shadow = 0, outside_cone = 0;
    const double cos_outer = std::cos(spot.outer_cone_deg * M_PI / 180);
    for (int y = 0; y < scene->camera.height; ++y) {
      for (int x = 0; x < scene->camera.width; ++x) {
        const size_t i = coverage.Index(x, y);
        if (!coverage.lit[i]) continue;
        const Vec3d point_in_world = coverage.point_in_world[i].cast<double>();
        const Vec3d normal = coverage.normal_in_world[i].cast<double>();
        const Vec3d from_light = (point_in_world - spot.position).normalized();
        if (from_light.dot(spot.direction) < cos_outer - 1e-3) {
          outside_cone += std::isnan(rendered.visibility.at(x, y));  // unlit by the spot: no frame to compare
          continue;
        }
        if (std::isnan(rendered.visibility.at(x, y)) || normal.dot(-from_light) < 0.05) continue;  // grazing
        Ray ray;
        ray.origin = (point_in_world + 1e-5 * normal).cast<float>();
        ray.direction = (spot.position - point_in_world).cast<float>();
        ray.t_far = 1.0f - 1e-5f;
        const double by_ray = scene->caster.Occluded(ray) ? 0.0 : 1.0;
        ++counted;
        in_shadow += by_ray == 0.0;
        agree += std::abs(rendered.visibility.at(x, y) - by_ray) < 0.5;
      }
    }
    const double share = double(agree) / counted;
    std::printf("spot of %.0f degrees at (%.2f, %.2f, %.2f): %.2f%% of %zu lit pixels agree with the shadow rays (%zu in "
                "shadow, %zu beyond the cone)\n",
                spot.outer_cone_deg, spot.position.x(), spot.position.y(), spot.position.z(), 100 * share, counted,
                in_shadow, outside_cone);
    EXPECT_GT(counted, 1000u);
    EXPECT_GT(in_shadow, 200u);
    if (!cube) {
      EXPECT_GT(outside_cone, 500u);  // the cone's edge is in view (the wide one lights it all)
    }
    EXPECT_GE(share, 0.99) << spot.outer_cone_deg;
  }
}

// A point light's normal offset in the frame follows the lookup point's depth along the
// light's view (ShadowNormalOffset: 3 texels where the point is), on a coarse map where the
// offset moves shadow edges by whole pixels: the frame's visibility against the CPU filter
// (ReferenceShadowVisibility, which takes the offset from ShadowNormalOffset) at the lit
// pixels. The lamp among the vases (a cube map of 64² faces: an offset taken at the bounding
// radius instead is 3 to 5 times too large near the lamp) and a light outside the bounds on
// the vases' side (one view, 96²: the far side's offset twice the centre's).
TEST(ProjectorRenderer, PointLightNormalOffsetFollowsTheDepthInTheFrame) {
  Context();
  const auto scene = VasesOnAFloor();
  Box3d bounds;
  for (const TriangleMesh& mesh : scene->meshes) bounds.extend(mesh.Bounds());
  for (const auto& [position, map_size] : {std::pair{LampAmongTheVases().position, 64},
                                           std::pair{Vec3d(0.55, -0.55, 0.35), 96}}) {
    VirtualLight light;
    light.type = VirtualLight::Type::kPoint;
    light.position = position;
    light.intensity = Vec3d::Ones();
    light.shadows = true;
    ImageF reference(scene->camera.width, scene->camera.height, 1, std::numeric_limits<float>::quiet_NaN());
    const LightVisibility rendered =
        RenderLightVisibility(*scene, light, map_size, [&](const ProjectorRenderer& renderer, const Coverage& coverage) {
          for (int y = 0; y < scene->camera.height; ++y) {
            for (int x = 0; x < scene->camera.width; ++x) {
              const size_t i = coverage.Index(x, y);
              if (!coverage.lit[i]) continue;
              reference.at(x, y) = static_cast<float>(ReferenceShadowVisibility(
                  *scene, renderer, 0, coverage.point_in_world[i].cast<double>(), coverage.normal_in_world[i].cast<double>()));
            }
          }
        });
    EXPECT_EQ(rendered.faces, ShadowMapIsCube(bounds, light) ? 6 : 1);
    size_t counted = 0, agree = 0, edge = 0;
    for (int y = 0; y < scene->camera.height; ++y) {
      for (int x = 0; x < scene->camera.width; ++x) {
        const float v = rendered.visibility.at(x, y), r = reference.at(x, y);
        if (std::isnan(v) || std::isnan(r)) continue;
        ++counted;
        edge += r > 0.02f && r < 0.98f;
        agree += std::abs(v - r) < 0.1f;
      }
    }
    const double share = double(agree) / counted;
    std::printf("light at (%.2f, %.2f, %.2f), %d faces of %d²: %.2f%% of %zu lit pixels agree with the CPU filter "
                "(%zu on an edge)\n",
                position.x(), position.y(), position.z(), rendered.faces, map_size, 100 * share, counted, edge);
    EXPECT_GT(counted, 3000u);
    EXPECT_GT(edge, 150u);  // the edges are pixels wide: the offset moves them by pixels
    EXPECT_GE(share, 0.99) << position.transpose();
  }
}

// The passes that keep the nearest surfaces cull the back faces of closed, outward meshes
// (IsClosedAndOutward) only from outside their solids: from inside, a mesh's own back faces are
// what the eye sees first. (Lamps inside a mesh's bounds but outside its solid, whose passes
// cull, are PointLightAmongTheObjectsShadowsAsShadowRaysSay's in the wall scene, and the
// goldens and the CPU references are drawn culled from outside.) A lamp inside wall_occluder's
// box standing on the floor: the box shadows the whole floor, as shadow rays say (culled, its
// map would hold none of the box). A projector inside that box scaled into a 2 x 2 x 3 m room
// about the floor, looking through its wall at a vase outside: it sees only the room's back
// faces (hit, not lit), so its frame is black and its bare render the room's walls at every
// pixel (culled, it would see and light the vase through the wall, and nothing beside it).
TEST(ProjectorRenderer, ClosedMeshesAreCulledOnlyFromOutsideTheirSolids) {
  Context();
  TriangleMesh box = WallOccluderPart("checker");  // x -0.1..0.1, y -0.4..-0.2, z 0..0.3
  ASSERT_TRUE(IsClosedAndOutward(box));
  {
    box.Transform(Rigid3d(Mat3d::Identity(), Vec3d(0, 0.3, 0)));  // centred on the origin
    const auto scene = FloorScene({box}, SmallCamera(130), LookAt(Vec3d(0, -0.9, 1.3), Vec3d::Zero(), Vec3d::UnitZ()));
    VirtualLight lamp;
    lamp.type = VirtualLight::Type::kPoint;
    lamp.position = Vec3d(0.0, 0.0, 0.15);  // inside the box
    lamp.intensity = Vec3d::Ones();
    const LightVisibility rendered = RenderLightVisibility(*scene, lamp, 256);
    size_t floor = 0, dark = 0;
    for (int y = 0; y < scene->camera.height; ++y) {
      for (int x = 0; x < scene->camera.width; ++x) {
        const size_t i = rendered.coverage.Index(x, y);
        if (!rendered.coverage.lit[i] || rendered.coverage.object_id[i] != 0 || std::isnan(rendered.visibility.at(x, y))) continue;
        ++floor;
        dark += rendered.visibility.at(x, y) < 0.01f;
      }
    }
    std::printf("lamp inside the box: %zu of %zu lit floor pixels in its shadow\n", dark, floor);
    EXPECT_GT(floor, 2000u);
    EXPECT_EQ(dark, floor);
  }
  TriangleMesh room = box;
  for (Vec3f& p : room.positions) p = Vec3f(10 * p.x(), 10 * p.y(), 10 * p.z() - 0.1f);  // z -0.1..2.9
  TriangleMesh vase = *MakeBuiltinObject("vase");
  vase.Transform(Rigid3d(Mat3d::Identity(), Vec3d(0, 2.0, 0)));
  const auto scene = FloorScene({room, vase}, SmallCamera(130), LookAt(Vec3d(0, 0, 1.0), Vec3d(0, 2.0, 0.1), Vec3d::UnitZ()));
  ASSERT_TRUE(IsClosedAndOutward(scene->meshes[1]));
  scene->appearance.ambient = Vec3d::Constant(0.1);  // what the projector would light shows without a light
  ProjectorRenderer renderer(scene->meshes, scene->reflectance, scene->appearance);
  const Coverage coverage = renderer.RenderCoverage(scene->camera, scene->proj_from_world, 60.0);
  size_t room_hits = 0;
  for (size_t i = 0; i < coverage.lit.size(); ++i) room_hits += coverage.object_id[i] == 1;
  EXPECT_EQ(room_hits, coverage.lit.size());
  EXPECT_EQ(coverage.NumLit(), 0u);
  const ImageF frame = renderer.RenderLinearFrame(scene->camera, scene->proj_from_world, ViewerFrameOptions(*scene));
  EXPECT_EQ(*std::max_element(frame.values().begin(), frame.values().end()), 0.0f);
  const ImageF albedo = renderer.RenderAlbedo(scene->camera, scene->proj_from_world);
  float least = 1;
  for (int y = 0; y < albedo.height(); ++y) {
    for (int x = 0; x < albedo.width(); ++x) least = std::min(least, albedo.at(x, y, 0));
  }
  EXPECT_GT(least, 0.0f) << "the bare render draws the room's walls at every pixel";
}

TEST(ProjectorRenderer, ShadowMapLargerThanGlTexturesIsACheckError) {
  Context();
  const auto scene = LoadScene("wall_occluder_2proj.json");
  GLint max_texture_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture_size);
  RendererOptions options;
  for (const int size : {0, max_texture_size + 1}) {
    options.shadow_map_size = size;
    EXPECT_THROW(ProjectorRenderer(scene->meshes, scene->reflectance, scene->appearance, options), CheckError) << size;
  }
  options.shadow_map_size = 1;
  EXPECT_NO_THROW(ProjectorRenderer(scene->meshes, scene->reflectance, scene->appearance, options));
}

TEST(GlProgram, MissingShaderIsNamed) {
  Context();
  try {
    GlProgram program({"mesh.vert"}, {"no_such.frag"});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such.frag"), std::string::npos);
  }
}

TEST(GlProgram, CompileAndLinkErrorsNameTheFileAndLine) {
  Context();
  // A shared file first (with #version), then the broken one: its error is on its own line 3.
  const std::vector<EmbeddedFile> sources = {
      {"plain.vert", "#version 450 core\nvoid main() { gl_Position = vec4(0.0); }\n"},
      {"prelude.glsl", "#version 450 core\nfloat Half(float x) { return 0.5 * x; }\n"},
      {"broken.frag", "out vec4 colour;\nvoid main() {\n  colour = vec4(Half(no_such_value));\n}\n"},
      {"needs_input.frag", "in vec3 v_never_written;\nout vec4 colour;\nvoid main() { colour = vec4(v_never_written, 1.0); }\n"},
  };
  try {
    GlProgram program({"plain.vert"}, {"prelude.glsl", "broken.frag"}, {}, sources);
    FAIL() << "compiled a broken shader";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.frag:3"), std::string::npos) << e.what();
  }
  try {
    GlProgram program({"plain.vert"}, {"prelude.glsl", "needs_input.frag"}, {}, sources);
    FAIL() << "linked a fragment input no vertex shader writes";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("link error (plain.vert + prelude.glsl+needs_input.frag)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace shaderlamps
