#include "shaderlamps/calibration/calibrate.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "shaderlamps/calibration/synthetic.h"

namespace shaderlamps {
namespace {

double RelativeKError(const PinholeCamera& estimate, const PinholeCamera& truth) {
  return (estimate.K() - truth.K()).norm() / truth.K().norm();
}

TEST(CalibrateProjector, RecoversNoiseFreeProjectorTo1e8) {
  for (const char* object : {"vase", "palace"}) {
    SyntheticRigOptions options;
    options.object = object;
    options.skew = 0.8;
    const SyntheticRig rig = MakeSyntheticRig(options);
    const CalibrationResult result = CalibrateProjector(rig.fiducials, 1024, 768);
    ASSERT_TRUE(result.report.success) << result.report.failure;
    EXPECT_LT(RelativeKError(*result.camera, rig.camera), 1e-8) << object;
    const Vec3d centre = result.proj_from_world->InverseOrigin();
    EXPECT_LT((centre - rig.proj_from_world.InverseOrigin()).norm() / centre.norm(), 1e-8);
    EXPECT_LT(result.report.rms_px, 1e-6);
    EXPECT_EQ(result.report.num_inliers, 20u);
  }
}

// Clicks made in a 1024x768 frame calibrated as 640x480 (a wrong --resolution) put more than a
// quarter outside the frame: a failure naming the first with its line. One click beyond the
// frame is a mis-click for certain: left out, the rest solve as without it. At the frame's
// edge within kMaxClickOutsideFramePx a click is taken.
TEST(CalibrateProjector, ClicksBeyondTheFrameAreMisclicksOrAWrongResolution) {
  const SyntheticRig rig = MakeSyntheticRig(SyntheticRigOptions());
  std::vector<Correspondence> clicks = rig.fiducials;
  for (size_t i = 0; i < clicks.size(); ++i) clicks[i].line = static_cast<int>(i) + 2;
  std::vector<size_t> outside;
  for (size_t i = 0; i < clicks.size(); ++i) {
    if (clicks[i].pixel.x() > 641 || clicks[i].pixel.y() > 481) outside.push_back(i);
  }
  ASSERT_GT(outside.size(), clicks.size() / 4);
  const CalibrationResult wrong = CalibrateProjector(clicks, 640, 480);
  EXPECT_FALSE(wrong.report.success);
  const Correspondence& c = clicks[outside[0]];
  EXPECT_EQ(wrong.report.failure,
            fmt::format("no solution, because {} of 20 fiducials lie outside the 640x480 frame, the first '{}' (line {}) at "
                        "({:.1f}, {:.1f}) px (is the resolution right?)",
                        outside.size(), c.id, c.line, c.pixel.x(), c.pixel.y()));

  const CalibrationResult all_in = CalibrateProjector(clicks, 1024, 768);
  ASSERT_TRUE(all_in.report.success) << all_in.report.failure;
  clicks[0].pixel = Vec2d(-0.9, 768.9);  // within the edge's tolerance: taken (and voted away as a mis-click)
  const CalibrationResult at_edge = CalibrateProjector(clicks, 1024, 768);
  ASSERT_TRUE(at_edge.report.success) << at_edge.report.failure;
  for (const std::string& w : at_edge.report.warnings) EXPECT_EQ(w.find("outside the"), std::string::npos) << w;
  clicks[0].pixel = Vec2d(-1.1, 300.0);
  const CalibrationResult left_out = CalibrateProjector(clicks, 1024, 768);
  ASSERT_TRUE(left_out.report.success) << left_out.report.failure;
  EXPECT_EQ(left_out.report.num_points, 20u);
  EXPECT_EQ(left_out.report.num_inliers, 19u);
  ASSERT_EQ(left_out.report.points.size(), 20u);
  EXPECT_EQ(left_out.report.points.front().id, clicks[0].id);  // in the input's order
  EXPECT_FALSE(left_out.report.points.front().inlier);
  EXPECT_NE(std::find(left_out.report.warnings.begin(), left_out.report.warnings.end(),
                      "1 fiducial(s) outside the 1024x768 frame, left out: " + clicks[0].id),
            left_out.report.warnings.end());
  // The other 19 clicks alone give the same projector.
  const CalibrationResult without = CalibrateProjector(std::vector<Correspondence>(clicks.begin() + 1, clicks.end()), 1024, 768);
  ASSERT_TRUE(without.report.success);
  EXPECT_LT((left_out.camera->K() - without.camera->K()).norm(), 1e-6 * without.camera->K().norm());
}

TEST(CalibrateProjector, RmsMatchesTheNoiseAndCentreIsClose) {
  // Expected RMS for n points, 11 parameters, click noise of RMS magnitude sigma:
  // sigma * sqrt((2n - 11) / (2n)).
  const int n = 20;
  const double sigma = 0.5;
  const double expected = sigma * std::sqrt((2.0 * n - 11) / (2.0 * n));
  for (const char* object : {"vase", "palace"}) {
    double mean_rms = 0, mean_centre_error = 0, mean_distance = 0, mean_normalised = 0;
    const int trials = 30;
    for (int trial = 0; trial < trials; ++trial) {
      SyntheticRigOptions options;
      options.object = object;
      options.num_fiducials = n;
      options.pixel_noise_px = sigma;
      options.seed = 100 + trial;
      const SyntheticRig rig = MakeSyntheticRig(options);
      const CalibrationResult result = CalibrateProjector(rig.fiducials, 1024, 768);
      ASSERT_TRUE(result.report.success) << result.report.failure;
      EXPECT_EQ(result.report.num_inliers, size_t(n));
      mean_rms += result.report.rms_px / trials;
      const Vec3d error = result.proj_from_world->InverseOrigin() - rig.proj_from_world.InverseOrigin();
      mean_centre_error += error.norm() / trials;
      mean_distance += rig.proj_from_world.translation.norm() / trials;
      // The error measured in the reported standard deviations (a chi-like figure, ~1.6 for
      // three independent axes).
      mean_normalised += error.cwiseQuotient(result.report.stddev.centre).norm() / std::sqrt(3.0) / trials;
    }
    // The mean of 30 RMS values has a standard error of about 3 % here.
    EXPECT_NEAR(mean_rms, expected, 0.1 * expected) << object;
    // The reported uncertainty of the centre predicts its actual error.
    EXPECT_LT(mean_normalised, 2.0) << object;
    EXPECT_GT(mean_normalised, 0.4) << object;
    EXPECT_LT(mean_centre_error, 0.06 * mean_distance) << object;
    std::printf("%s, sigma 0.5 px, n 20: mean RMS %.4f px (expected %.4f); projector centre error "
                "mean %.1f mm at %.2f m (%.2f%%), %.2f reported sigmas\n",
                object, mean_rms, expected, 1e3 * mean_centre_error, mean_distance,
                100 * mean_centre_error / mean_distance, mean_normalised);
  }
}

TEST(CalibrateProjector, RejectsThirtyPercentMisclicksAndMatchesTheCleanRun) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SyntheticRigOptions options;
    options.pixel_noise_px = 0.5;
    options.outlier_fraction = 0.3;
    options.seed = seed;
    const SyntheticRig rig = MakeSyntheticRig(options);
    const CalibrationResult result = CalibrateProjector(rig.fiducials, 1024, 768);
    ASSERT_TRUE(result.report.success) << result.report.failure;
    std::vector<Correspondence> clean;
    for (size_t i = 0; i < rig.fiducials.size(); ++i) {
      EXPECT_EQ(result.report.points[i].inlier, !rig.is_outlier[i]) << "seed " << seed << " fiducial " << i;
      if (!rig.is_outlier[i]) clean.push_back(rig.fiducials[i]);
    }
    EXPECT_EQ(result.report.num_inliers, 14u);
    CalibrationOptions no_ransac;
    no_ransac.use_ransac = false;
    const CalibrationResult clean_result = CalibrateProjector(clean, 1024, 768, no_ransac);
    ASSERT_TRUE(clean_result.report.success);
    EXPECT_LT(RelativeKError(*result.camera, *clean_result.camera), 1e-7) << "seed " << seed;
    EXPECT_LT((result.proj_from_world->InverseOrigin() - clean_result.proj_from_world->InverseOrigin()).norm(), 1e-7);
    EXPECT_NE(result.report.BriefReport().find("rejected as mis-clicks"), std::string::npos);
  }
}

TEST(CalibrateProjector, CoplanarFiducialsAreRefusedThenSolvedWithKnownIntrinsics) {
  SyntheticRigOptions options;
  options.object = "wall_occluder";
  options.coplanar = true;
  options.offset = Vec3d(0.3, -1.5, 0.3);
  options.pixel_noise_px = 0.3;
  const SyntheticRig rig = MakeSyntheticRig(options);
  const CalibrationResult refused = CalibrateProjector(rig.fiducials, 1024, 768);
  EXPECT_FALSE(refused.report.success);
  EXPECT_NE(refused.report.failure.find("on a plane"), std::string::npos) << refused.report.failure;
  EXPECT_NE(refused.report.failure.find("pose-only"), std::string::npos);

  CalibrationOptions pose_only;
  pose_only.known_intrinsics = rig.camera;
  const CalibrationResult result = CalibrateProjector(rig.fiducials, 1024, 768, pose_only);
  ASSERT_TRUE(result.report.success) << result.report.failure;
  EXPECT_TRUE(result.report.pose_only);
  EXPECT_LT(result.report.rms_px, 0.6);
  EXPECT_LT((result.proj_from_world->InverseOrigin() - rig.proj_from_world.InverseOrigin()).norm(), 0.01);
}

TEST(CalibrateProjector, PoseOnlyWorksForGeneralFiducialsToo) {
  SyntheticRigOptions options;
  const SyntheticRig rig = MakeSyntheticRig(options);
  CalibrationOptions pose_only;
  pose_only.known_intrinsics = rig.camera;
  const CalibrationResult result = CalibrateProjector(rig.fiducials, 1024, 768, pose_only);
  ASSERT_TRUE(result.report.success) << result.report.failure;
  EXPECT_LT((result.proj_from_world->InverseOrigin() - rig.proj_from_world.InverseOrigin()).norm(), 1e-8);
}

TEST(CalibrateProjector, EstimatesRadialDistortionWhenAsked) {
  SyntheticRigOptions options;
  options.object = "palace";  // fills the image, so distortion matters
  options.offset = Vec3d(-0.6, -1.0, 0.55);
  options.distortion = {-0.15, 0.05, 0, 0};
  options.num_fiducials = 40;
  const SyntheticRig rig = MakeSyntheticRig(options);
  CalibrationOptions without;
  without.inlier_threshold_px = 50;
  const CalibrationResult ignored = CalibrateProjector(rig.fiducials, 1024, 768, without);
  CalibrationOptions with = without;
  with.estimate_distortion = true;
  const CalibrationResult modelled = CalibrateProjector(rig.fiducials, 1024, 768, with);
  ASSERT_TRUE(modelled.report.success);
  EXPECT_LT(modelled.report.rms_px, 1e-6);
  EXPECT_GT(ignored.report.rms_px, 0.1);
  EXPECT_NEAR(modelled.camera->distortion.k1, -0.15, 1e-6);
  EXPECT_NEAR(modelled.camera->distortion.k2, 0.05, 1e-5);
}

TEST(CalibrateProjector, OptionsFixSkewAspectAndPrincipalPoint) {
  SyntheticRigOptions options;
  options.pixel_noise_px = 0.5;
  const SyntheticRig rig = MakeSyntheticRig(options);
  CalibrationOptions fixed;
  fixed.fix_skew = true;
  fixed.fix_aspect_ratio = true;
  fixed.fix_principal_point = true;
  fixed.principal_point = Vec2d(512, 700);
  const CalibrationResult result = CalibrateProjector(rig.fiducials, 1024, 768, fixed);
  ASSERT_TRUE(result.report.success);
  EXPECT_EQ(result.camera->skew, 0.0);
  EXPECT_EQ(result.camera->fx, result.camera->fy);
  EXPECT_EQ(result.camera->cx, 512.0);
  EXPECT_EQ(result.camera->cy, 700.0);
  EXPECT_NEAR(result.camera->fx, 1800, 4 * result.report.stddev.fx);
  EXPECT_GT(result.report.stddev.fx, 0);
}

TEST(CalibrateProjector, WarnsAboutFewClusteredPointsAndReportsStddev) {
  SyntheticRigOptions options;
  options.num_fiducials = 8;
  options.pixel_noise_px = 0.5;
  const SyntheticRig rig = MakeSyntheticRig(options);
  const CalibrationResult result = CalibrateProjector(rig.fiducials, 1024, 768);
  ASSERT_TRUE(result.report.success);
  bool few = false;
  for (const auto& w : result.report.warnings) few = few || w.find("only 8 fiducials") != std::string::npos;
  EXPECT_TRUE(few);
  EXPECT_GT(result.report.stddev.fx, 0);
  EXPECT_GT(result.report.stddev.centre.norm(), 0);
  const nlohmann::json j = result.report.ToJson();
  EXPECT_EQ(j["num_points"], 8);
  EXPECT_EQ(j["points"].size(), 8u);
}

}  // namespace
}  // namespace shaderlamps
