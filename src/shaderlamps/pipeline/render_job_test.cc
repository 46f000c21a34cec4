// The render job end to end, against small golden frames (tests/golden/, 160 x 120, 8-bit
// PNG of the drive values). On a mismatch the actual frame and a diff image are written to
// build/test_output/golden/; scripts/promote-goldens copies reviewed actual frames over the
// goldens.
#include "shaderlamps/pipeline/render_job.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "shaderlamps/pipeline/example_projects_for_tests.h"

#include "shaderlamps/core/json.h"
#include "shaderlamps/geometry/rigid3.h"
#include "shaderlamps/image/color.h"
#include "shaderlamps/image/image_io.h"
#include "shaderlamps/pipeline/physical_scene.h"
#include "shaderlamps/render/gl_context.h"
#include "shaderlamps/render/renderer.h"

namespace shaderlamps {
namespace {

// Compares with a tolerance: at most 2/255 off on 99.5 % of the values, mean below 0.5/255.
void ExpectMatchesGolden(const Image8& actual, const std::string& name) {
  const std::string golden_path = std::string(SL_SOURCE_DIR) + "/tests/golden/" + name + ".png";
  const std::string out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/golden";
  std::filesystem::create_directories(out_dir);
  const std::string actual_path = out_dir + "/" + name + ".png";
  WritePng(actual_path, actual);
  ASSERT_TRUE(std::filesystem::exists(golden_path))
      << "no golden " << golden_path << "; review " << actual_path << " and run scripts/promote-goldens";
  const Image8 golden = ReadPng8(golden_path);
  ASSERT_TRUE(golden.SameShape(actual)) << name;
  Image8 diff(actual.width(), actual.height(), actual.channels());
  size_t off = 0;
  double sum = 0;
  for (size_t i = 0; i < actual.values().size(); ++i) {
    const int d = std::abs(int(actual.values()[i]) - int(golden.values()[i]));
    diff.values()[i] = static_cast<uint8_t>(std::min(255, 16 * d));
    off += d > 2;
    sum += d;
  }
  const double share_off = double(off) / actual.values().size(), mean = sum / actual.values().size();
  std::printf("%s: %.3f%% of values more than 2/255 off, mean %.3f/255\n", name.c_str(), 100 * share_off, mean);
  if (share_off > 0.005 || mean > 0.5) {
    WritePng(out_dir + "/" + name + "_diff.png", diff);
    ADD_FAILURE() << name << ": " << 100 * share_off << "% of values more than 2/255 off, mean " << mean
                  << "/255; actual " << actual_path << ", diff " << out_dir << "/" << name << "_diff.png";
  }
}

TEST(RunRenderJob, VaseAndPalaceFramesMatchTheirGoldens) {
  for (const char* example : {"vase_2proj", "palace_3proj"}) {
    const Project project = SmallExample(std::string(example) + ".json", 160);
    RenderJobOptions options;
    options.out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/render_job/" + example;
    const RenderJobReport report = RunRenderJob(project, options);
    ASSERT_EQ(report.frames.size(), project.projectors.size());
    EXPECT_TRUE(report.automatic_brightness);
    EXPECT_GT(report.brightness, 0);
    size_t lit = 0, clipped = 0;
    for (const ProjectorFrame& frame : report.frames) {
      lit += frame.lit_pixels;
      clipped += frame.clipped_pixels;
      EXPECT_GT(frame.lit_pixels, 500u);
      EXPECT_TRUE(std::filesystem::exists(options.out_dir + "/frame_" + frame.name + ".png"));
      EXPECT_TRUE(std::filesystem::exists(options.out_dir + "/linear_" + frame.name + ".exr"));
      ExpectMatchesGolden(RoundTo8Bit(frame.frame), std::string(example) + "_" + frame.name);
    }
    // The automatic s clips only the 0.1 % of all lit values (3 per pixel) above the 99.9th
    // percentile.
    EXPECT_LE(clipped, 3 * lit / 1000 + 1) << example;
    EXPECT_TRUE(std::filesystem::exists(options.out_dir + "/render.json"));
  }
}

TEST(RunRenderJob, UserBrightnessIsUsedAndClippingCounted) {
  Project project = SmallExample("vase_2proj.json", 160);
  RenderJobOptions options;
  options.write_files = false;
  const RenderJobReport automatic = RunRenderJob(project, options);
  options.brightness = automatic.brightness * 20;
  const RenderJobReport bright = RunRenderJob(project, options);
  EXPECT_FALSE(bright.automatic_brightness);
  EXPECT_DOUBLE_EQ(bright.brightness, automatic.brightness * 20);
  EXPECT_GT(bright.frames[0].clipped_pixels, automatic.frames[0].clipped_pixels + bright.frames[0].lit_pixels / 10);
}

TEST(RunRenderJob, EightBitFramesAreTheSixteenBitFramesRoundedOrDithered) {
  Project project = SmallExample("vase_2proj.json", 160);
  RenderJobOptions options;
  const std::string base = std::string(SL_TEST_OUTPUT_DIR) + "/render_job/vase_";
  options.out_dir = base + "16bit";
  const RenderJobReport sixteen = RunRenderJob(project, options);
  for (const bool dither : {false, true}) {
    project.render.frame_bits = 8;
    project.render.dither = dither;
    options.out_dir = base + (dither ? "8bit_dithered" : "8bit_rounded");
    const RenderJobReport eight = RunRenderJob(project, options);
    ASSERT_EQ(eight.frames.size(), sixteen.frames.size());
    EXPECT_EQ(eight.brightness, sixteen.brightness);
    for (size_t p = 0; p < eight.frames.size(); ++p) {
      const std::string path = options.out_dir + "/frame_" + eight.frames[p].name + ".png";
      EXPECT_EQ(ReadPngHeader(path).bit_depth, 8) << path;
      EXPECT_EQ(ReadPngHeader(base + "16bit/frame_" + sixteen.frames[p].name + ".png").bit_depth, 16);
      const Image8 file = ReadPng8(path);
      const Image16& v16 = sixteen.frames[p].frame;
      ASSERT_TRUE(file.width() == v16.width() && file.height() == v16.height() && file.channels() == v16.channels());
      size_t changed = 0, rounded_up = 0, rounded_down = 0;
      for (size_t i = 0; i < file.values().size(); ++i) {
        const double level = v16.values()[i] / 257.0;
        if (dither) {
          // Each value the floor or the ceiling of v16 / 257 (DitherTo8Bit's own test checks
          // the block means).
          ASSERT_TRUE(file.values()[i] == std::floor(level) || file.values()[i] == std::ceil(level)) << i;
          rounded_up += file.values()[i] > std::lround(level);
          rounded_down += file.values()[i] < std::lround(level);
        } else {
          // Each value the nearest of the 256 levels: round(v16 / 257).
          ASSERT_EQ(file.values()[i], static_cast<int>(std::lround(level))) << i;
        }
        // The frame the job hands on (to the digital twin) is the file's.
        ASSERT_EQ(eight.frames[p].frame.values()[i], file.values()[i] * 257) << i;
        changed += eight.frames[p].frame.values()[i] != v16.values()[i];
      }
      EXPECT_GT(changed, file.values().size() / 20) << "the 16-bit frames use levels between the 8-bit ones";
      if (dither) {
        // Dithering moves some values off the nearest level, as many up as down.
        std::printf("%s: %zu values off a level, dithered %zu up and %zu down from the nearest\n",
                    eight.frames[p].name.c_str(), changed, rounded_up, rounded_down);
        EXPECT_GT(rounded_up, changed / 20);
        EXPECT_GT(rounded_down, changed / 20);
      }
    }
    const nlohmann::json json = ReadJsonFile(options.out_dir + "/render.json");
    const JsonReader summary(json, "render.json");
    EXPECT_EQ(summary.GetInt("frame_bits"), 8);
    EXPECT_EQ(summary.GetBool("dither", !dither), dither);
  }
}

// The project's render.shadow_map_size reaches the renderer (automatic without one): a coarse
// map widens the palace's filtered shadow edges, so frames differ there (and not on most of
// the lit values), and render.json records the size.
TEST(RunRenderJob, ProjectShadowMapSizeIsRendered) {
  Project project = SmallExample("palace_3proj.json", 160);
  RenderJobOptions options;
  options.write_files = false;
  const RenderJobReport fine = RunRenderJob(project, options);
  const PhysicalScene scene = BuildPhysicalScene(project);
  EXPECT_EQ(fine.shadow_map_size,
            AutomaticShadowMapSize(scene, project.appearance.lights, ProjectorCameras(project), ProjectorPoses(project)));
  project.render.shadow_map_size = 64;
  options.write_files = true;
  options.out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/render_job/palace_shadow_map_64";
  options.brightness = fine.brightness;  // the same s, so that the frames compare value for value
  const RenderJobReport coarse = RunRenderJob(project, options);
  ASSERT_EQ(coarse.frames.size(), fine.frames.size());
  size_t differ = 0, lit = 0;
  for (size_t p = 0; p < fine.frames.size(); ++p) {
    const Image16& a = fine.frames[p].frame;
    const Image16& b = coarse.frames[p].frame;
    for (size_t i = 0; i < a.values().size(); ++i) differ += std::abs(int(a.values()[i]) - int(b.values()[i])) > 2 * 257;
    lit += fine.frames[p].lit_pixels;
  }
  std::printf("palace, 64^2 against automatic (%d^2) shadow maps: %zu of %zu lit values more than 2/255 apart\n",
              fine.shadow_map_size, differ, 3 * lit);
  EXPECT_GT(differ, 3 * lit / 200);
  EXPECT_LT(differ, 3 * lit / 2);
  const nlohmann::json json = ReadJsonFile(options.out_dir + "/render.json");
  EXPECT_EQ(JsonReader(json, "render.json").GetInt("shadow_map_size"), 64);
  EXPECT_EQ(JsonReader(json, "render.json").GetString("shadow_filter"), "tent");
}

// A project's render.shadow_filter reaches the renderer, and the automatic map is sized for
// its edges; a size the project sets stays as set.
TEST(RendererOptionsFor, CarriesTheShadowFilterAndSizesTheMapForIt) {
  Project project = SmallExample("palace_3proj.json", 160);
  const PhysicalScene scene = BuildPhysicalScene(project);
  const std::vector<PinholeCamera> cameras = ProjectorCameras(project);
  const std::vector<Rigid3d> poses = ProjectorPoses(project);
  const RendererOptions tent = RendererOptionsFor(project, scene, cameras, poses);
  EXPECT_EQ(tent.shadow_filter, ShadowFilter::kTent);
  EXPECT_EQ(tent.shadow_map_size, AutomaticShadowMapSize(scene, project.appearance.lights, cameras, poses));
  project.render.shadow_filter = ShadowFilter::kBilinear;
  const RendererOptions bilinear = RendererOptionsFor(project, scene, cameras, poses);
  EXPECT_EQ(bilinear.shadow_filter, ShadowFilter::kBilinear);
  EXPECT_EQ(bilinear.shadow_map_size,
            AutomaticShadowMapSize(scene, project.appearance.lights, cameras, poses, ShadowFilter::kBilinear));
  EXPECT_LT(bilinear.shadow_map_size, tent.shadow_map_size);
  project.render.shadow_map_size = 512;
  EXPECT_EQ(RendererOptionsFor(project, scene, cameras, poses).shadow_map_size, 512);
}

// The automatic shadow map size puts the filtered shadow edge at one pixel of the finest
// projector, checked against a second path: the median depth of the GL coverage pass over all
// of each projector's pixels (the size's own estimate casts rays through a grid of them); for
// the palace's directional light and the vase's and the wall's point lights, and a point light
// among the wall scene's objects (a cube map, its edge at the bounding radius from the light).
TEST(AutomaticShadowMapSize, MakesTheShadowEdgeOnePixelOfTheFinestProjector) {
  HeadlessGlContext context;
  for (const std::string example : {"palace_3proj.json", "vase_2proj.json", "wall_occluder_2proj.json",
                                    "wall_occluder_2proj.json, the light among the objects"}) {
    std::vector<int> sizes;
    for (const int width : {160, 320}) {
      Project project = SmallExample(example.substr(0, example.find(',')), width);
      const bool among = example.find("among") != std::string::npos;
      if (among) project.appearance.lights.at(0).position = Vec3d(0.25, -0.6, 0.15);
      const PhysicalScene scene = BuildPhysicalScene(project);
      const std::vector<PinholeCamera> cameras = ProjectorCameras(project);
      const std::vector<Rigid3d> poses = ProjectorPoses(project);
      const int size = AutomaticShadowMapSize(scene, project.appearance.lights, cameras, poses);
      ProjectorRenderer renderer(scene.meshes, scene.reflectance, ResolveSceneAppearance(project, scene));
      double finest_pixel = std::numeric_limits<double>::infinity();
      for (size_t p = 0; p < cameras.size(); ++p) {
        const Coverage coverage = renderer.RenderCoverage(cameras[p], poses[p], project.render.theta_max_deg);
        std::vector<float> depths;
        for (const float depth : coverage.depth) {
          if (std::isfinite(depth)) depths.push_back(depth);
        }
        ASSERT_FALSE(depths.empty());
        std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
        finest_pixel = std::min(finest_pixel, depths[depths.size() / 2] / cameras[p].fx);
      }
      ASSERT_EQ(project.appearance.lights.size(), 1u) << example;
      EXPECT_EQ(ShadowMapIsCube(scene.bounds, project.appearance.lights[0]), among) << example;
      const double edge_pixels = ShadowEdgeWidth(scene.bounds, project.appearance.lights[0], size) / finest_pixel;
      std::printf("%s, projectors %d pixels wide: automatic shadow map %d^2, edge %.3f pixels\n", example.c_str(),
                  width,
                  size, edge_pixels);
      EXPECT_GT(edge_pixels, 0.9) << example << " " << width;
      EXPECT_LT(edge_pixels, 1.1) << example << " " << width;
      // The bilinear filter's edge is 1 texel, the tent's 2: the same edge from a map half as
      // many texels per side (a cube map's guard bands on top of each).
      const int bilinear = AutomaticShadowMapSize(scene, project.appearance.lights, cameras, poses, ShadowFilter::kBilinear);
      const double bilinear_edge_pixels =
          ShadowEdgeWidth(scene.bounds, project.appearance.lights[0], bilinear, ShadowFilter::kBilinear) / finest_pixel;
      std::printf("  bilinear filter: %d^2, edge %.3f pixels\n", bilinear, bilinear_edge_pixels);
      EXPECT_GT(bilinear_edge_pixels, 0.9) << example << " " << width;
      EXPECT_LT(bilinear_edge_pixels, 1.1) << example << " " << width;
      EXPECT_NEAR(double(size) / bilinear, 2.0, among ? 0.1 : 0.02) << example << " " << width;
      sizes.push_back(size);
    }
    EXPECT_NEAR(double(sizes[1]) / sizes[0], 2.0, 0.02) << example;  // twice the resolution, half the pixel
  }

  // No projector sees the scene: the largest map; a projector whose pixels are tiny on it (a
  // long lens): the largest too, not more; no light casting shadows: the smallest.
  Project project = SmallExample("palace_3proj.json", 160);
  const PhysicalScene scene = BuildPhysicalScene(project);
  const std::vector<VirtualLight>& lights = project.appearance.lights;
  PinholeCamera camera = ProjectorCameras(project)[0];
  const Rigid3d pose = ProjectorPoses(project)[0];
  const Vec3d away = scene.bounds.center() + Vec3d(0, 0, 100);
  EXPECT_EQ(AutomaticShadowMapSize(scene, lights, {camera}, {LookAt(away, away + Vec3d(0, 0, 1), Vec3d::UnitY())}),
            kMaxShadowMapSize);
  EXPECT_EQ(AutomaticShadowMapSize(scene, {}, {camera}, {pose}), kMinShadowMapSize);
  std::vector<VirtualLight> unshadowed = lights;
  unshadowed[0].shadows = false;
  EXPECT_EQ(AutomaticShadowMapSize(scene, unshadowed, {camera}, {pose}), kMinShadowMapSize);
  camera.fx *= 1000;
  camera.fy *= 1000;
  EXPECT_EQ(AutomaticShadowMapSize(scene, lights, {camera}, {pose}), kMaxShadowMapSize);
}

}  // namespace
}  // namespace shaderlamps
