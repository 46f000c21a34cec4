// Projector calibration from fiducials (paper §4.1): a projector is a pinhole camera in
// reverse, so from >= 6 known 3D points and the projector pixels that light them we estimate
// P = K [R | t] by normalised DLT inside RANSAC over minimal 6-point samples, decompose it
// (RQ) into intrinsics and pose, and refine all parameters by minimising the reprojection
// error with Ceres (Levenberg-Marquardt, robust loss, then plain least squares on the
// inliers). With known intrinsics, a PnP solve (homography-based when the fiducials are
// coplanar) gives the pose, refined the same way with the intrinsics fixed.
//
// Pixels follow docs/conventions.md (origin at the top-left pixel corner). Numerical failure
// (too few or degenerate fiducials) is reported in CalibrationReport, not thrown.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shaderlamps/calibration/correspondence.h"
#include "shaderlamps/geometry/pinhole_camera.h"
#include "shaderlamps/geometry/rigid3.h"

namespace shaderlamps {

struct CalibrationOptions {
  // Intrinsics model (ignored when known_intrinsics is set).
  bool fix_skew = false;             // skew = 0
  bool fix_aspect_ratio = false;     // fy = fx (square pixels)
  bool fix_principal_point = false;  // keep (cx, cy) at principal_point, or the DLT estimate
  std::optional<Vec2d> principal_point;
  bool estimate_distortion = false;  // radial k1, k2 (tangential stays 0)

  // Pose only: intrinsics (with distortion) known, e.g. from a previous calibration.
  std::optional<PinholeCamera> known_intrinsics;

  // Robustness against mis-clicks.
  bool use_ransac = true;
  double inlier_threshold_px = 6.0;  // a fiducial further off than this is an outlier
  int ransac_max_iterations = 3000;
  double ransac_confidence = 0.9999;
  unsigned ransac_seed = 0;
  double loss_scale_px = 2.0;  // Cauchy loss scale in the robust refinement

  int max_iterations = 200;  // Levenberg-Marquardt

  // Returns an empty string if valid, else what is wrong.
  std::string Check() const;
};

struct FiducialResidual {
  std::string id;
  int line = 0;
  Vec2d pixel = Vec2d::Zero();        // as clicked
  Vec2d reprojected = Vec2d::Zero();  // through the calibrated projector
  double residual_px = 0;
  bool inlier = true;
};

// One standard deviation of each estimated parameter, from the Jacobian at the solution and
// the residual variance (0 for fixed parameters).
struct ParameterStddev {
  double fx = 0, fy = 0, cx = 0, cy = 0, skew = 0, k1 = 0, k2 = 0;
  Vec3d rotation_deg = Vec3d::Zero();  // angle-axis components
  Vec3d translation = Vec3d::Zero();   // world units
  Vec3d centre = Vec3d::Zero();        // projector centre in the world, world units
};

struct CalibrationReport {
  bool success = false;
  std::string failure;  // "no solution, because ..." when !success
  size_t num_points = 0;
  size_t num_inliers = 0;
  double rms_px = 0;          // over inliers
  double max_px = 0;          // over inliers
  double initial_rms_px = 0;  // linear estimate, over inliers
  int iterations = 0;
  int ransac_iterations = 0;
  bool pose_only = false;
  double image_coverage = 0;  // bounding box of inlier pixels / image area
  std::vector<FiducialResidual> points;
  ParameterStddev stddev;
  std::vector<std::string> warnings;
  double time_s = 0;

  // A few lines for people: RMS, max, inliers, warnings.
  std::string BriefReport() const;
  nlohmann::json ToJson() const;
};

struct CalibrationResult {
  std::optional<PinholeCamera> camera;      // intrinsics with width/height
  std::optional<Rigid3d> proj_from_world;
  CalibrationReport report;
};

// How far beyond the frame (docs/conventions.md: [0, width] x [0, height]) a fiducial's pixel
// may lie, for sub-pixel click refinement at the frame's edge. A click farther out is a
// mis-click for certain: left out of the solve, reported as rejected (inlier false in
// report.points, which keeps the input's order) with a warning naming it. More than kMaxShareOutsideFrame of the
// clicks outside is a failure: the resolution is wrong, or the file is another projector's
// (at 1024x768, clicks made at 1920x1080 put about half outside).
constexpr double kMaxClickOutsideFramePx = 1.0;
constexpr double kMaxShareOutsideFrame = 0.25;

// Precondition: options.Check() is empty; width, height > 0. Fails (report.failure) where more
// than kMaxShareOutsideFrame of the enabled fiducials lie beyond the frame.
CalibrationResult CalibrateProjector(const std::vector<Correspondence>& fiducials, int width,
                                     int height, const CalibrationOptions& options = {});

// Reprojection error (px) of one correspondence; +infinity behind the projector.
double ReprojectionError(const PinholeCamera& camera, const Rigid3d& proj_from_world,
                         const Correspondence& c);

}  // namespace shaderlamps
