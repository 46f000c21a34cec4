#include "shaderlamps/pipeline/simulate_job.h"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "shaderlamps/pipeline/example_projects_for_tests.h"

#include "shaderlamps/core/error.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/image/image_io.h"
#include "shaderlamps/pipeline/render_job.h"

namespace shaderlamps {
namespace {

ViewMetrics RenderAndSimulate(const Project& project, const std::string& name) {
  RenderJobOptions render;
  render.out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/simulate_job/" + name + "/frames";
  RunRenderJob(project, render);
  SimulateJobOptions simulate;
  simulate.frames_dir = render.out_dir;
  simulate.out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/simulate_job/" + name + "/sim";
  const SimulateJobReport report = RunSimulateJob(project, simulate);
  const nlohmann::json metrics = ReadJsonFile(simulate.out_dir + "/metrics.json");
  for (const char* key : {"psnr_db", "ssim", "delta_e_mean", "delta_e_p95", "seam_score", "coverage"}) {
    EXPECT_TRUE(metrics.contains(key)) << key;
    EXPECT_TRUE(std::isfinite(metrics[key].get<double>())) << key;
  }
  for (const Viewer& v : project.viewers) {
    for (const char* prefix : {"perceived_", "target_", "delta_e_", "ratio_"}) {
      EXPECT_NO_THROW(ReadPng8(simulate.out_dir + "/" + prefix + v.name + ".png")) << prefix << v.name;
    }
  }
  return report.viewers[0].metrics;
}

TEST(RunSimulateJob, WhenRealityMatchesTheEstimatesTheViewerSeesTheTarget) {
  const Project project = SmallExample("vase_2proj.json", 256, 160);
  const ViewMetrics m = RenderAndSimulate(project, "vase_exact");
  std::printf("vase, reality = estimates: PSNR %.1f dB, SSIM %.3f, dE mean %.2f p95 %.2f, seam %.3f, coverage %.3f\n",
              m.psnr_db, m.ssim, m.delta_e_mean, m.delta_e_p95, m.seam_score, m.coverage);
  EXPECT_GT(m.psnr_db, 25.0);
  EXPECT_LT(m.delta_e_mean, 3.0);
  EXPECT_GT(m.coverage, 0.9);
}

// The vase's light a spot aimed at the vase's middle, its cone's edge across the vase: the
// frames (render/) and the target (the twin's shading) both follow the cone, so the viewer
// still sees the target; the same frames under a point light's target do not.
TEST(RunSimulateJob, ASpotLightsConeIsWhatTheViewerSees) {
  Project project = SmallExample("vase_2proj.json", 256, 160);
  VirtualLight& light = project.appearance.lights.at(0);
  light.type = VirtualLight::Type::kSpot;
  light.direction = (Vec3d(0, 0, 0.15) - light.position).normalized();
  light.inner_cone_deg = 3;
  light.outer_cone_deg = 6;
  const ViewMetrics m = RenderAndSimulate(project, "vase_spot");
  std::printf("vase under a spot: PSNR %.1f dB, SSIM %.3f, dE mean %.2f p95 %.2f, coverage %.3f\n", m.psnr_db, m.ssim,
              m.delta_e_mean, m.delta_e_p95, m.coverage);
  EXPECT_GT(m.psnr_db, 25.0);
  EXPECT_LT(m.delta_e_mean, 3.0);
  // The spot's frames against the target of the point light it was.
  SimulateJobOptions simulate;
  simulate.frames_dir = std::string(SL_TEST_OUTPUT_DIR) + "/simulate_job/vase_spot/frames";
  simulate.out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/simulate_job/vase_spot/against_point";
  light.type = VirtualLight::Type::kPoint;
  try {  // frames of another appearance than the project's: an error unless asked for
    RunSimulateJob(project, simulate);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(simulate.frames_dir + "/render.json: at /source/appearance:", 0), 0u) << e.what();
  }
  simulate.check_source = false;
  const ViewMetrics against_point = RunSimulateJob(project, simulate).viewers[0].metrics;
  std::printf("the same frames, the point light's target: PSNR %.1f dB, dE mean %.2f\n", against_point.psnr_db,
              against_point.delta_e_mean);
  EXPECT_GT(against_point.delta_e_mean, 2 * m.delta_e_mean);
}

// A viewer turned away from the objects has nothing to compare: one line naming the project
// and the viewer (it was an internal error writing its empty heat maps).
TEST(RunSimulateJob, AViewerWhoSeesNoObjectIsAClearError) {
  Project project = SmallExample("vase_2proj.json", 160, 120);
  RenderJobOptions render;
  render.out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/simulate_job/vase_turned_away/frames";
  RunRenderJob(project, render);
  project.viewers.at(1).target = project.viewers[1].position + (project.viewers[1].position - project.viewers[1].target);
  SimulateJobOptions simulate;
  simulate.frames_dir = render.out_dir;
  simulate.out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/simulate_job/vase_turned_away/sim";
  try {
    RunSimulateJob(project, simulate);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(project.file + ": viewer 'side' sees none of the objects from [0.9, -0.8, 0.3] "
                                                         "towards [1.8, -1.6, 0.43]",
                                          0),
              0u)
        << e.what();
  }
}

// render.json's brightness scales the target the frames are compared with: one that no render
// writes (0, negative) is an error naming the file and key, not metrics of a black target.
TEST(RunSimulateJob, ABrightnessNoRenderWritesIsAClearError) {
  const Project project = SmallExample("vase_2proj.json", 160, 120);
  RenderJobOptions render;
  render.out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/simulate_job/vase_bad_brightness/frames";
  RunRenderJob(project, render);
  const std::string render_json = render.out_dir + "/render.json";
  for (const double brightness : {0.0, -2.0}) {
    nlohmann::json summary = ReadJsonFile(render_json);
    summary["brightness"] = brightness;
    WriteJsonFile(render_json, summary);
    SimulateJobOptions simulate;
    simulate.frames_dir = render.out_dir;
    simulate.out_dir = std::string(SL_TEST_OUTPUT_DIR) + "/simulate_job/vase_bad_brightness/sim";
    try {
      RunSimulateJob(project, simulate);
      ADD_FAILURE() << "no error for " << brightness;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                fmt::format("{}: at /brightness: expected a finite number > 0, found {}", render_json, brightness));
    }
  }
}

TEST(RunSimulateJob, AGainMismatchShowsInTheMetrics) {
  Project project = SmallExample("wall_occluder_2proj.json", 256, 160);
  const ViewMetrics exact = RenderAndSimulate(project, "wall_exact");
  TrueProjectorSettings mismatch;
  mismatch.name = project.projectors[1].name;
  mismatch.gain = Vec3d(1.1, 1.1, 1.1);
  project.reality.projectors.push_back(mismatch);
  const ViewMetrics off = RenderAndSimulate(project, "wall_mismatch");
  std::printf("wall: exact PSNR %.2f dB dE %.3f; 10%% gain mismatch: PSNR %.2f dB dE %.3f\n", exact.psnr_db,
              exact.delta_e_mean, off.psnr_db, off.delta_e_mean);
  EXPECT_LT(off.psnr_db, exact.psnr_db);
  EXPECT_GT(off.delta_e_mean, exact.delta_e_mean);
}

TEST(RunSimulateJob, EightBitFramesAreWhatTheTwinSees) {
  Project project = SmallExample("vase_2proj.json", 256, 160);
  const ViewMetrics sixteen = RenderAndSimulate(project, "vase_16bit");
  project.render.frame_bits = 8;
  const ViewMetrics eight = RenderAndSimulate(project, "vase_8bit");
  std::printf("vase, reality = estimates: 16-bit frames PSNR %.2f dB dE %.3f; 8-bit dithered frames PSNR %.2f dB dE %.3f\n",
              sixteen.psnr_db, sixteen.delta_e_mean, eight.psnr_db, eight.delta_e_mean);
  // The twin reads the 8-bit files (their quantisation shows, a little).
  EXPECT_NE(eight.psnr_db, sixteen.psnr_db);
  EXPECT_NEAR(eight.delta_e_mean, sixteen.delta_e_mean, 0.5);
  EXPECT_GT(eight.psnr_db, 25.0);
}

TEST(RunSimulateJob, InterreflectionAddsLight) {
  Project project = SmallExample("wall_occluder_2proj.json", 256, 160);
  RenderAndSimulate(project, "wall_direct");
  project.reality.bounces = 1;
  project.reality.samples = 4;
  RenderAndSimulate(project, "wall_bounce");
  const std::string base = std::string(SL_TEST_OUTPUT_DIR) + "/simulate_job/";
  const ImageF direct = ReadExr(base + "wall_direct/sim/perceived_front.exr");
  const ImageF bounce = ReadExr(base + "wall_bounce/sim/perceived_front.exr");
  double sum_direct = 0, sum_bounce = 0;
  for (size_t i = 0; i < direct.values().size(); ++i) {
    sum_direct += direct.values()[i];
    sum_bounce += bounce.values()[i];
    EXPECT_GE(bounce.values()[i], direct.values()[i] * 0.999f);
  }
  // An open scene: most reflected light leaves, so the gain is small but strictly positive.
  EXPECT_GT(sum_bounce, sum_direct * 1.0001);
}

TEST(MakeTrueProjectors, AppliesTheRealitySection) {
  Project project = SmallExample("vase_2proj.json", 256, 160);
  TrueProjectorSettings t;
  t.name = "left";
  t.position_offset = Vec3d(0.01, 0, 0);
  t.gain = Vec3d(0.9, 1.0, 1.1);
  t.black_level = 0.01;
  project.reality.projectors.push_back(t);
  const std::vector<TrueProjector> projectors = MakeTrueProjectors(project);
  EXPECT_NEAR((projectors[0].proj_from_world.InverseOrigin() - project.projectors[0].CentreInWorld()).x(), 0.01, 1e-12);
  EXPECT_EQ(projectors[0].response.gain, Vec3d(0.9, 1.0, 1.1));
  EXPECT_EQ(projectors[0].response.black_level, 0.01);
  EXPECT_EQ(projectors[1].response.gain, project.projectors[1].response.gain);
}

}  // namespace
}  // namespace shaderlamps
