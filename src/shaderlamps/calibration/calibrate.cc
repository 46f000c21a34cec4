#include "shaderlamps/calibration/calibrate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <Eigen/SVD>
#include <fmt/format.h>

#include "shaderlamps/calibration/dlt.h"
#include "shaderlamps/calibration/refine.h"
#include "shaderlamps/core/check.h"
#include "shaderlamps/core/timer.h"
#include "shaderlamps/geometry/projection_matrix.h"

namespace shaderlamps {
namespace {

double MatrixReprojectionError(const Mat34d& P, const Correspondence& c) {
  const auto pixel = ProjectWithMatrix(P, c.point_in_world);
  return pixel ? (*pixel - c.pixel).norm() : std::numeric_limits<double>::infinity();
}

struct RansacOutcome {
  std::vector<char> inlier;
  int iterations = 0;
};

// RANSAC over minimal 6-point DLT samples; MSAC scoring (truncated squared error).
RansacOutcome RansacDlt(const std::vector<Correspondence>& fiducials, const CalibrationOptions& options) {
  const size_t n = fiducials.size();
  RansacOutcome best;
  best.inlier.assign(n, 1);
  double best_score = std::numeric_limits<double>::infinity();
  size_t best_count = 0;
  std::mt19937 rng(options.ransac_seed);
  const double threshold2 = options.inlier_threshold_px * options.inlier_threshold_px;
  int needed = options.ransac_max_iterations;
  std::vector<size_t> indices(n);
  std::iota(indices.begin(), indices.end(), 0);
  std::vector<Correspondence> sample(6);
  DltOptions dlt_options;
  dlt_options.min_spread_ratio = 1e-2;  // minimal samples must be well spread to be useful
  int iteration = 0;
  for (; iteration < needed && iteration < options.ransac_max_iterations; ++iteration) {
    for (int k = 0; k < 6; ++k) {  // partial Fisher-Yates
      std::uniform_int_distribution<size_t> pick(k, n - 1);
      std::swap(indices[k], indices[pick(rng)]);
      sample[k] = fiducials[indices[k]];
    }
    const DltResult dlt = EstimateProjectionMatrixDlt(sample, dlt_options);
    if (!dlt.P) continue;
    double score = 0;
    size_t count = 0;
    std::vector<char> inlier(n, 0);
    for (size_t i = 0; i < n; ++i) {
      const double e = MatrixReprojectionError(*dlt.P, fiducials[i]);
      const double e2 = e * e;
      if (e2 < threshold2) {
        inlier[i] = 1;
        ++count;
        score += e2;
      } else {
        score += threshold2;
      }
    }
    if (count >= 6 && score < best_score) {
      best_score = score;
      best_count = count;
      best.inlier = std::move(inlier);
      // Adaptive number of iterations for the inlier ratio seen so far.
      const double ratio = double(best_count) / double(n);
      const double p_good_sample = std::pow(ratio, 6);
      if (p_good_sample > 1 - 1e-12) {
        needed = iteration + 1;
      } else if (p_good_sample > 0) {
        needed = static_cast<int>(std::ceil(std::log(1 - options.ransac_confidence) / std::log(1 - p_good_sample)));
      }
    }
  }
  best.iterations = iteration;
  if (best_count == 0) best.inlier.assign(n, 1);
  return best;
}

std::vector<Correspondence> Select(const std::vector<Correspondence>& all, const std::vector<char>& keep) {
  std::vector<Correspondence> out;
  for (size_t i = 0; i < all.size(); ++i) {
    if (keep[i]) out.push_back(all[i]);
  }
  return out;
}

// Pose from known intrinsics. Coplanar fiducials: a homography from the plane to normalised
// image coordinates, decomposed as H ~ [r1 r2 t] (Zhang 2000). Otherwise DLT on normalised
// coordinates, P ~ [R | t], with R projected onto SO(3).
std::optional<Rigid3d> SolvePnp(const std::vector<Correspondence>& fiducials, const PinholeCamera& camera,
                                std::string* failure) {
  std::vector<Correspondence> normalised = fiducials;
  std::vector<Vec3d> points;
  for (Correspondence& c : normalised) {
    const Vec3d ray = camera.Unproject(c.pixel);
    c.pixel = ray.head<2>();
    points.push_back(c.point_in_world);
  }
  if (fiducials.size() < 4) {
    *failure = fmt::format("no solution, because there are {} fiducials and pose estimation needs at least 4", fiducials.size());
    return std::nullopt;
  }
  const Vec3d spread = PointSpread(points);
  if (spread(1) < 1e-3) {
    *failure = "no solution, because the 3D points lie (nearly) on a line";
    return std::nullopt;
  }
  auto orthonormalise = [](const Mat3d& m) {
    const Eigen::JacobiSVD<Mat3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3d r = svd.matrixU() * svd.matrixV().transpose();
    if (r.determinant() < 0) r = -r;
    return r;
  };
  if (spread(2) < 0.05 || fiducials.size() < 6) {
    // Plane frame: origin at the centroid, z along the normal.
    Vec3d mean = Vec3d::Zero();
    for (const Vec3d& p : points) mean += p;
    mean /= double(points.size());
    Mat3d scatter = Mat3d::Zero();
    for (const Vec3d& p : points) scatter += (p - mean) * (p - mean).transpose();
    const Eigen::JacobiSVD<Mat3d> svd(scatter, Eigen::ComputeFullU);
    Mat3d plane_from_world_rotation = svd.matrixU().transpose();
    if (plane_from_world_rotation.determinant() < 0) plane_from_world_rotation.row(2) *= -1;
    const Rigid3d plane_from_world(plane_from_world_rotation, -(plane_from_world_rotation * mean));
    // Homography by DLT with Hartley normalisation of both sides.
    const size_t n = normalised.size();
    std::vector<Vec2d> q(n), x(n);
    for (size_t i = 0; i < n; ++i) {
      q[i] = (plane_from_world * points[i]).head<2>();
      x[i] = normalised[i].pixel;
    }
    auto similarity = [](const std::vector<Vec2d>& v) {
      Vec2d mean = Vec2d::Zero();
      for (const Vec2d& p : v) mean += p;
      mean /= double(v.size());
      double d = 0;
      for (const Vec2d& p : v) d += (p - mean).norm();
      const double s = std::sqrt(2.0) * double(v.size()) / std::max(d, 1e-300);
      Mat3d t = Mat3d::Identity();
      t(0, 0) = t(1, 1) = s;
      t.block<2, 1>(0, 2) = -s * mean;
      return t;
    };
    const Mat3d Tq = similarity(q), Tx = similarity(x);
    Eigen::MatrixXd A(2 * n, 9);
    for (size_t i = 0; i < n; ++i) {
      const Vec3d a = Tq * q[i].homogeneous();
      const Vec3d b = Tx * x[i].homogeneous();
      A.row(2 * i) << 0, 0, 0, -b.z() * a.transpose(), b.y() * a.transpose();
      A.row(2 * i + 1) << b.z() * a.transpose(), 0, 0, 0, -b.x() * a.transpose();
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> h_svd(A, Eigen::ComputeFullV);
    const Eigen::VectorXd h = h_svd.matrixV().col(8);
    Mat3d H;
    H << h.segment<3>(0).transpose(), h.segment<3>(3).transpose(), h.segment<3>(6).transpose();
    H = Tx.inverse() * H * Tq;
    double lambda = 2.0 / (H.col(0).norm() + H.col(1).norm());
    if (H(2, 2) * lambda < 0) lambda = -lambda;  // the plane's centroid is in front
    Mat3d r;
    r.col(0) = lambda * H.col(0);
    r.col(1) = lambda * H.col(1);
    r.col(2) = r.col(0).cross(r.col(1));
    const Rigid3d cam_from_plane(orthonormalise(r), lambda * H.col(2));
    if (!cam_from_plane.translation.allFinite()) {
      *failure = "no solution, because the fiducials do not determine a homography";
      return std::nullopt;
    }
    return cam_from_plane * plane_from_world;
  }
  const DltResult dlt = EstimateProjectionMatrixDlt(normalised);
  if (!dlt.P) {
    *failure = dlt.failure;
    return std::nullopt;
  }
  Mat34d P = *dlt.P;
  const double scale = std::cbrt(P.leftCols<3>().determinant());
  P /= scale;
  return Rigid3d(orthonormalise(P.leftCols<3>()), P.col(3));
}

void ComputeResiduals(const std::vector<Correspondence>& fiducials, const PinholeCamera& camera,
                      const Rigid3d& proj_from_world, double threshold, CalibrationReport* report) {
  report->points.clear();
  for (const Correspondence& c : fiducials) {
    FiducialResidual r;
    r.id = c.id;
    r.line = c.line;
    r.pixel = c.pixel;
    const auto pixel = camera.Project(proj_from_world * c.point_in_world);
    r.reprojected = pixel.value_or(Vec2d::Constant(std::numeric_limits<double>::quiet_NaN()));
    r.residual_px = pixel ? (*pixel - c.pixel).norm() : std::numeric_limits<double>::infinity();
    r.inlier = r.residual_px < threshold;
    report->points.push_back(r);
  }
}

void Summarise(CalibrationReport* report, int width, int height) {
  double sum2 = 0, max = 0;
  size_t count = 0;
  Vec2d lo = Vec2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const FiducialResidual& r : report->points) {
    if (!r.inlier) continue;
    sum2 += r.residual_px * r.residual_px;
    max = std::max(max, r.residual_px);
    ++count;
    lo = lo.cwiseMin(r.pixel);
    hi = hi.cwiseMax(r.pixel);
  }
  report->num_inliers = count;
  report->rms_px = count ? std::sqrt(sum2 / double(count)) : 0;
  report->max_px = max;
  report->image_coverage = count ? std::max(0.0, (hi - lo).prod()) / (double(width) * height) : 0;
}

void AddWarnings(const PinholeCamera& camera, CalibrationReport* report) {
  if (report->num_inliers < 10) {
    report->warnings.push_back(fmt::format("only {} fiducials; use 10 or more (the paper uses about 20)", report->num_inliers));
  }
  if (report->image_coverage < 0.25) {
    report->warnings.push_back(fmt::format("the fiducials cover {:.0f}% of the image (bounding box); spread them over at least a quarter", 100 * report->image_coverage));
  }
  const double throw_ratio = camera.fx / camera.width;
  if (!(throw_ratio > 0.3 && throw_ratio < 10)) {
    report->warnings.push_back(fmt::format("focal length fx = {:.1f} px is implausible for a {} px wide projector (throw ratio {:.2f})", camera.fx, camera.width, throw_ratio));
  }
  const size_t outliers = report->num_points - report->num_inliers;
  if (outliers > 0) {
    std::string ids;
    for (const FiducialResidual& r : report->points) {
      if (!r.inlier) ids += (ids.empty() ? "" : ", ") + r.id;
    }
    report->warnings.push_back(fmt::format("{} fiducial(s) rejected as mis-clicks: {}", outliers, ids));
  }
}

}  // namespace

std::string CalibrationOptions::Check() const {
  if (!(std::isfinite(inlier_threshold_px) && inlier_threshold_px > 0)) return "inlier_threshold_px must be finite and > 0";
  if (!(loss_scale_px > 0)) return "loss_scale_px must be > 0";
  if (!(ransac_confidence > 0 && ransac_confidence < 1)) return "ransac_confidence must be in (0, 1)";
  if (ransac_max_iterations < 1) return "ransac_max_iterations must be >= 1";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (known_intrinsics && !(known_intrinsics->fx > 0 && known_intrinsics->fy > 0)) return "known intrinsics need fx, fy > 0";
  return "";
}

double ReprojectionError(const PinholeCamera& camera, const Rigid3d& proj_from_world, const Correspondence& c) {
  const auto pixel = camera.Project(proj_from_world * c.point_in_world);
  return pixel ? (*pixel - c.pixel).norm() : std::numeric_limits<double>::infinity();
}

CalibrationResult CalibrateProjector(const std::vector<Correspondence>& all_fiducials, int width,
                                     int height, const CalibrationOptions& options) {
  const std::string problem = options.Check();
  SL_CHECK_MSG(problem.empty(), "invalid CalibrationOptions: {}", problem);
  SL_CHECK(width > 0 && height > 0);
  Timer timer;
  CalibrationResult result;
  CalibrationReport& report = result.report;
  // A click lies in the projector's frame: one beyond it (by more than kMaxClickOutsideFramePx)
  // is a mis-click for certain, left out of the solve and reported as one; more than
  // kMaxShareOutsideFrame of them is a wrong resolution or another projector's file.
  std::vector<Correspondence> enabled, fiducials;  // fiducials: the enabled ones in the frame
  std::vector<size_t> outside;                     // indices into enabled
  for (const Correspondence& c : all_fiducials) {
    if (!(c.weight > 0)) continue;
    const Vec2d& px = c.pixel;
    const bool in_frame = px.x() >= -kMaxClickOutsideFramePx && px.x() <= width + kMaxClickOutsideFramePx &&
                          px.y() >= -kMaxClickOutsideFramePx && px.y() <= height + kMaxClickOutsideFramePx;
    if (in_frame) {
      fiducials.push_back(c);
    } else {
      outside.push_back(enabled.size());
    }
    enabled.push_back(c);
  }
  report.num_points = enabled.size();
  report.pose_only = options.known_intrinsics.has_value();
  if (outside.size() > kMaxShareOutsideFrame * report.num_points) {
    const Correspondence& c = enabled[outside[0]];
    report.failure = fmt::format("no solution, because {} of {} fiducials lie outside the {}x{} frame, the first '{}'{} at "
                                 "({:.1f}, {:.1f}) px (is the resolution right?)",
                                 outside.size(), report.num_points, width, height, c.id,
                                 c.line > 0 ? fmt::format(" (line {})", c.line) : "", c.pixel.x(), c.pixel.y());
    report.time_s = timer.ElapsedSeconds();
    return result;
  }

  // Step 1: linear estimate (inside RANSAC when there are enough points to vote).
  PinholeCamera camera;
  Rigid3d proj_from_world;
  std::vector<char> inlier(fiducials.size(), 1);
  if (report.pose_only) {
    camera = *options.known_intrinsics;
    camera.width = width;
    camera.height = height;
    const auto pose = SolvePnp(fiducials, camera, &report.failure);
    if (!pose) {
      report.time_s = timer.ElapsedSeconds();
      return result;
    }
    proj_from_world = *pose;
  } else {
    if (options.use_ransac && fiducials.size() >= 8) {
      const RansacOutcome ransac = RansacDlt(fiducials, options);
      inlier = ransac.inlier;
      report.ransac_iterations = ransac.iterations;
    }
    const DltResult dlt = EstimateProjectionMatrixDlt(Select(fiducials, inlier));
    if (!dlt.P) {
      report.failure = dlt.failure;
      report.time_s = timer.ElapsedSeconds();
      return result;
    }
    const auto decomposed = DecomposeProjectionMatrix(*dlt.P);
    if (!decomposed) {
      report.failure = "no solution, because the DLT matrix cannot be decomposed";
      report.time_s = timer.ElapsedSeconds();
      return result;
    }
    camera = PinholeCamera::FromK(decomposed->K, width, height);
    proj_from_world = decomposed->cam_from_world;
    if (options.fix_principal_point && options.principal_point) {
      camera.cx = options.principal_point->x();
      camera.cy = options.principal_point->y();
    }
  }
  {
    double sum2 = 0;
    size_t count = 0;
    for (size_t i = 0; i < fiducials.size(); ++i) {
      if (!inlier[i]) continue;
      const double e = ReprojectionError(camera, proj_from_world, fiducials[i]);
      sum2 += e * e;
      ++count;
    }
    report.initial_rms_px = count ? std::sqrt(sum2 / double(count)) : 0;
  }

  // Step 2: robust refinement (Cauchy loss) from the linear estimate.
  internal::RefineSettings settings;
  settings.fix_intrinsics = report.pose_only;
  settings.fix_skew = options.fix_skew;
  settings.fix_aspect_ratio = options.fix_aspect_ratio;
  settings.fix_principal_point = options.fix_principal_point;
  settings.estimate_distortion = options.estimate_distortion;
  settings.max_iterations = options.max_iterations;
  settings.cauchy_scale_px = options.loss_scale_px;
  const auto robust = internal::RefineProjector(Select(fiducials, inlier), settings, &camera, &proj_from_world);
  report.iterations = robust.iterations;

  // Step 3: classify every fiducial against the robust solution, then plain least squares
  // on the inliers (the maximum-likelihood estimate under Gaussian click noise).
  ComputeResiduals(fiducials, camera, proj_from_world, options.inlier_threshold_px, &report);
  for (size_t i = 0; i < fiducials.size(); ++i) inlier[i] = report.points[i].inlier;
  const size_t num_inliers = std::count(inlier.begin(), inlier.end(), char(1));
  if (num_inliers < (report.pose_only ? 4u : 6u)) {
    report.failure = fmt::format("no solution, because only {} fiducials agree with any projector within {} px", num_inliers, options.inlier_threshold_px);
    report.time_s = timer.ElapsedSeconds();
    return result;
  }
  settings.cauchy_scale_px = 0;
  settings.compute_stddev = true;
  const auto final_fit = internal::RefineProjector(Select(fiducials, inlier), settings, &camera, &proj_from_world);
  report.iterations += final_fit.iterations;
  report.stddev = final_fit.stddev;

  ComputeResiduals(enabled, camera, proj_from_world, options.inlier_threshold_px, &report);
  if (!outside.empty()) {
    std::string ids;
    for (const size_t i : outside) {
      report.points[i].inlier = false;
      ids += (ids.empty() ? "" : ", ") + enabled[i].id;
    }
    report.warnings.push_back(fmt::format("{} fiducial(s) outside the {}x{} frame, left out: {}", outside.size(), width, height, ids));
  }
  Summarise(&report, width, height);
  AddWarnings(camera, &report);
  report.success = true;
  report.time_s = timer.ElapsedSeconds();
  result.camera = camera;
  result.proj_from_world = proj_from_world;
  return result;
}

std::string CalibrationReport::BriefReport() const {
  if (!success) return "calibration failed: " + failure + "\n";
  std::string text = fmt::format(
      "calibrated from {} fiducials ({} inliers{}): RMS {:.3f} px, max {:.3f} px "
      "(linear estimate {:.3f} px), {} iterations, {:.1f} ms\n",
      num_points, num_inliers, pose_only ? ", pose only" : "", rms_px, max_px, initial_rms_px,
      iterations, time_s * 1e3);
  text += fmt::format("  1-sigma: fx {:.2f} px, fy {:.2f} px, cx {:.2f} px, cy {:.2f} px, centre ({:.4f}, {:.4f}, {:.4f})\n",
                      stddev.fx, stddev.fy, stddev.cx, stddev.cy, stddev.centre.x(), stddev.centre.y(), stddev.centre.z());
  for (const std::string& w : warnings) text += "  warning: " + w + "\n";
  return text;
}

nlohmann::json CalibrationReport::ToJson() const {
  nlohmann::json j;
  j["success"] = success;
  if (!success) j["failure"] = failure;
  j["rms_px"] = rms_px;
  j["max_px"] = max_px;
  j["initial_rms_px"] = initial_rms_px;
  j["num_points"] = num_points;
  j["num_inliers"] = num_inliers;
  j["iterations"] = iterations;
  j["ransac_iterations"] = ransac_iterations;
  j["pose_only"] = pose_only;
  j["image_coverage"] = image_coverage;
  j["time_s"] = time_s;
  j["stddev"] = {{"fx", stddev.fx}, {"fy", stddev.fy}, {"cx", stddev.cx}, {"cy", stddev.cy},
                 {"skew", stddev.skew}, {"k1", stddev.k1}, {"k2", stddev.k2},
                 {"rotation_deg", {stddev.rotation_deg.x(), stddev.rotation_deg.y(), stddev.rotation_deg.z()}},
                 {"translation", {stddev.translation.x(), stddev.translation.y(), stddev.translation.z()}},
                 {"centre", {stddev.centre.x(), stddev.centre.y(), stddev.centre.z()}}};
  j["warnings"] = warnings;
  j["points"] = nlohmann::json::array();
  for (const FiducialResidual& p : points) {
    j["points"].push_back({{"id", p.id}, {"residual_px", std::isfinite(p.residual_px) ? p.residual_px : -1.0},
                           {"inlier", p.inlier}, {"pixel", {p.pixel.x(), p.pixel.y()}}});
  }
  return j;
}

}  // namespace shaderlamps
