// Against the tool users would pick instead: OpenCV's cv::calibrateCamera (with
// CALIB_USE_INTRINSIC_GUESS, as non-planar rigs require) and cv::solvePnP, on the same
// synthetic rigs and the real Merton College data. Test-only; OpenCV is not a dependency of
// the library. Figures are printed for docs/performance.md.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "shaderlamps/calibration/calibrate.h"
#include "shaderlamps/calibration/merton_test_data.h"
#include "shaderlamps/calibration/synthetic.h"

namespace shaderlamps {
namespace {

struct OpenCvResult {
  PinholeCamera camera;
  Rigid3d proj_from_world;
  double rms_px = 0;
};

Rigid3d FromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Mat3d rotation;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rotation(i, j) = r.at<double>(i, j);
  }
  return Rigid3d(rotation, Vec3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
}

void ToCv(const std::vector<Correspondence>& fiducials, std::vector<cv::Point3f>* object,
          std::vector<cv::Point2f>* image) {
  for (const Correspondence& c : fiducials) {
    object->emplace_back(float(c.point_in_world.x()), float(c.point_in_world.y()), float(c.point_in_world.z()));
    image->emplace_back(float(c.pixel.x()), float(c.pixel.y()));
  }
}

// calibrateCamera with the guess a user would give (square pixels, principal point at the
// image centre, a typical focal length), no distortion.
OpenCvResult CalibrateWithOpenCv(const std::vector<Correspondence>& fiducials, int width, int height) {
  std::vector<std::vector<cv::Point3f>> object(1);
  std::vector<std::vector<cv::Point2f>> image(1);
  ToCv(fiducials, &object[0], &image[0]);
  cv::Mat K = (cv::Mat_<double>(3, 3) << 1.5 * width, 0, 0.5 * width, 0, 1.5 * width, 0.5 * height, 0, 0, 1);
  cv::Mat distortion = cv::Mat::zeros(5, 1, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  const int flags = cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K1 |
                    cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3;
  cv::calibrateCamera(object, image, cv::Size(width, height), K, distortion, rvecs, tvecs, flags,
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12));
  OpenCvResult result;
  result.camera.width = width;
  result.camera.height = height;
  result.camera.fx = K.at<double>(0, 0);
  result.camera.fy = K.at<double>(1, 1);
  result.camera.cx = K.at<double>(0, 2);
  result.camera.cy = K.at<double>(1, 2);
  result.proj_from_world = FromRvecTvec(rvecs[0], tvecs[0]);
  double sum2 = 0;
  for (const Correspondence& c : fiducials) {
    const double e = ReprojectionError(result.camera, result.proj_from_world, c);
    sum2 += e * e;
  }
  result.rms_px = std::sqrt(sum2 / fiducials.size());
  return result;
}

TEST(AgainstOpenCv, CalibrateCameraOnSyntheticRigs) {
  for (const char* object : {"vase", "palace"}) {
    double ours_rms = 0, cv_rms = 0, ours_centre = 0, cv_centre = 0, ours_k = 0, cv_k = 0;
    const int trials = 20;
    for (int trial = 0; trial < trials; ++trial) {
      SyntheticRigOptions options;
      options.object = object;
      options.pixel_noise_px = 0.5;
      options.seed = 500 + trial;
      const SyntheticRig rig = MakeSyntheticRig(options);
      CalibrationOptions same_model;  // OpenCV has no skew: compare like with like
      same_model.fix_skew = true;
      const CalibrationResult ours = CalibrateProjector(rig.fiducials, 1024, 768, same_model);
      ASSERT_TRUE(ours.report.success);
      const OpenCvResult cv = CalibrateWithOpenCv(rig.fiducials, 1024, 768);
      const Vec3d truth = rig.proj_from_world.InverseOrigin();
      ours_rms += ours.report.rms_px / trials;
      cv_rms += cv.rms_px / trials;
      ours_centre += (ours.proj_from_world->InverseOrigin() - truth).norm() / trials;
      cv_centre += (cv.proj_from_world.InverseOrigin() - truth).norm() / trials;
      ours_k += (ours.camera->K() - rig.camera.K()).norm() / rig.camera.K().norm() / trials;
      cv_k += (cv.camera.K() - rig.camera.K()).norm() / rig.camera.K().norm() / trials;
    }
    std::printf("%s synthetic (sigma 0.5 px, 20 fiducials, %d rigs): RMS ours %.4f px, OpenCV %.4f px; "
                "centre error ours %.1f mm, OpenCV %.1f mm; K error ours %.4f, OpenCV %.4f\n",
                object, trials, ours_rms, cv_rms, 1e3 * ours_centre, 1e3 * cv_centre, ours_k, cv_k);
    EXPECT_LE(ours_rms, cv_rms + 1e-4) << object;
    EXPECT_LE(ours_centre, cv_centre * 1.02) << object;
    EXPECT_LE(ours_k, cv_k * 1.02) << object;
  }
}

TEST(AgainstOpenCv, SolvePnpWithKnownIntrinsics) {
  double ours_centre = 0, cv_centre = 0;
  const int trials = 20;
  for (int trial = 0; trial < trials; ++trial) {
    SyntheticRigOptions options;
    options.pixel_noise_px = 0.5;
    options.seed = 700 + trial;
    const SyntheticRig rig = MakeSyntheticRig(options);
    CalibrationOptions pose_only;
    pose_only.known_intrinsics = rig.camera;
    const CalibrationResult ours = CalibrateProjector(rig.fiducials, 1024, 768, pose_only);
    ASSERT_TRUE(ours.report.success);
    std::vector<cv::Point3f> object;
    std::vector<cv::Point2f> image;
    ToCv(rig.fiducials, &object, &image);
    const cv::Mat K = (cv::Mat_<double>(3, 3) << rig.camera.fx, rig.camera.skew, rig.camera.cx, 0, rig.camera.fy, rig.camera.cy, 0, 0, 1);
    cv::Mat rvec, tvec;
    ASSERT_TRUE(cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_ITERATIVE));
    const Vec3d truth = rig.proj_from_world.InverseOrigin();
    ours_centre += (ours.proj_from_world->InverseOrigin() - truth).norm() / trials;
    cv_centre += (FromRvecTvec(rvec, tvec).InverseOrigin() - truth).norm() / trials;
  }
  std::printf("vase pose only (sigma 0.5 px, 20 fiducials, %d rigs): centre error ours %.2f mm, "
              "OpenCV solvePnP %.2f mm\n", trials, 1e3 * ours_centre, 1e3 * cv_centre);
  EXPECT_LE(ours_centre, cv_centre * 1.02);
}

TEST(AgainstOpenCv, CalibrateCameraOnMerton) {
  for (int view : {1, 2}) {
    const std::vector<Correspondence> pairs = merton_data::LoadView(view).pairs;
    CalibrationOptions same_model;
    same_model.fix_skew = true;
    same_model.inlier_threshold_px = 3.0;
    const CalibrationResult ours = CalibrateProjector(pairs, 1024, 768, same_model);
    ASSERT_TRUE(ours.report.success);
    const OpenCvResult cv = CalibrateWithOpenCv(pairs, 1024, 768);
    std::printf("Merton view %d (%zu pairs): RMS ours %.4f px, OpenCV %.4f px\n", view, pairs.size(),
                ours.report.rms_px, cv.rms_px);
    EXPECT_LE(ours.report.rms_px, cv.rms_px + 1e-4);
  }
}

}  // namespace
}  // namespace shaderlamps
