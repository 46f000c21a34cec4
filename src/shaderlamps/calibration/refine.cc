#include "shaderlamps/calibration/refine.h"

#include <cmath>
#include <memory>

#include <ceres/ceres.h>

namespace shaderlamps::internal {
namespace {

constexpr int kNumIntrinsics = 7;

Eigen::Matrix3d RotationFromAngleAxis(const double* angle_axis) {
  Eigen::Matrix3d r;
  ceres::AngleAxisToRotationMatrix(angle_axis, ceres::ColumnMajorAdapter3x3(r.data()));
  return r;
}

Vec3d CentreOf(const double* rotation, const double* translation) {
  const Eigen::Matrix3d r = RotationFromAngleAxis(rotation);
  return -(r.transpose() * Vec3d(translation[0], translation[1], translation[2]));
}

}  // namespace

RefineOutcome RefineProjector(const std::vector<Correspondence>& fiducials,
                              const RefineSettings& settings, PinholeCamera* camera,
                              Rigid3d* proj_from_world) {
  double intrinsics[kNumIntrinsics] = {camera->fx, camera->fy, camera->cx, camera->cy,
                                       camera->skew, camera->distortion.k1, camera->distortion.k2};
  if (settings.fix_skew && !settings.fix_intrinsics) intrinsics[4] = 0;
  if (!settings.estimate_distortion && !settings.fix_intrinsics) intrinsics[5] = intrinsics[6] = 0;
  if (settings.fix_aspect_ratio && !settings.fix_intrinsics) intrinsics[1] = intrinsics[0];
  double rotation[3], translation[3];
  const Eigen::Matrix3d r = proj_from_world->RotationMatrix();
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(r.data()), rotation);
  for (int i = 0; i < 3; ++i) translation[i] = proj_from_world->translation[i];

  ceres::Problem problem;
  const bool square = settings.fix_aspect_ratio && !settings.fix_intrinsics;
  for (const Correspondence& c : fiducials) {
    if (!(c.weight > 0)) continue;
    auto* cost = new ceres::AutoDiffCostFunction<ReprojectionResidual, 2, kNumIntrinsics, 3, 3>(
        new ReprojectionResidual{c.point_in_world, c.pixel, c.weight, square});
    ceres::LossFunction* loss =
        settings.cauchy_scale_px > 0 ? new ceres::CauchyLoss(settings.cauchy_scale_px) : nullptr;
    problem.AddResidualBlock(cost, loss, intrinsics, rotation, translation);
  }
  if (settings.fix_intrinsics) {
    problem.SetParameterBlockConstant(intrinsics);
  } else {
    std::vector<int> constant;
    if (settings.fix_aspect_ratio) constant.push_back(1);
    if (settings.fix_principal_point) {
      constant.push_back(2);
      constant.push_back(3);
    }
    if (settings.fix_skew) constant.push_back(4);
    if (!settings.estimate_distortion) {
      constant.push_back(5);
      constant.push_back(6);
    }
    if (!constant.empty()) {
      problem.SetManifold(intrinsics, new ceres::SubsetManifold(kNumIntrinsics, constant));
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = settings.max_iterations;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  RefineOutcome outcome;
  outcome.iterations = static_cast<int>(summary.iterations.size());
  outcome.converged = summary.termination_type == ceres::CONVERGENCE;

  if (settings.compute_stddev) {
    // Residual variance sigma^2 = 2 cost / (residuals - free parameters).
    int free_parameters = 6;
    if (!settings.fix_intrinsics) {
      free_parameters += 3 + (settings.fix_aspect_ratio ? 0 : 1) + (settings.fix_skew ? 0 : 1) -
                         (settings.fix_principal_point ? 2 : 0) + (settings.estimate_distortion ? 2 : 0);
    }
    const int dof = problem.NumResiduals() - free_parameters;
    if (dof > 0) {
      const double sigma2 = 2.0 * summary.final_cost / dof;
      ceres::Covariance::Options covariance_options;
      covariance_options.algorithm_type = ceres::DENSE_SVD;
      covariance_options.null_space_rank = -1;
      ceres::Covariance covariance(covariance_options);
      std::vector<std::pair<const double*, const double*>> blocks = {
          {intrinsics, intrinsics}, {rotation, rotation}, {translation, translation}, {rotation, translation}};
      if (settings.fix_intrinsics) blocks.erase(blocks.begin());
      if (covariance.Compute(blocks, &problem)) {
        ParameterStddev& s = outcome.stddev;
        if (!settings.fix_intrinsics) {
          double c[kNumIntrinsics * kNumIntrinsics];
          covariance.GetCovarianceBlock(intrinsics, intrinsics, c);
          auto sd = [&](int i) { return std::sqrt(std::max(0.0, sigma2 * c[i * kNumIntrinsics + i])); };
          s.fx = sd(0);
          s.fy = settings.fix_aspect_ratio ? s.fx : sd(1);
          s.cx = sd(2);
          s.cy = sd(3);
          s.skew = sd(4);
          s.k1 = sd(5);
          s.k2 = sd(6);
        }
        double crr[9], ctt[9], crt[9];
        covariance.GetCovarianceBlock(rotation, rotation, crr);
        covariance.GetCovarianceBlock(translation, translation, ctt);
        covariance.GetCovarianceBlock(rotation, translation, crt);
        Eigen::Matrix<double, 6, 6> pose_cov;
        pose_cov.topLeftCorner<3, 3>() = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(crr);
        pose_cov.bottomRightCorner<3, 3>() = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(ctt);
        pose_cov.topRightCorner<3, 3>() = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(crt);
        pose_cov.bottomLeftCorner<3, 3>() = pose_cov.topRightCorner<3, 3>().transpose();
        pose_cov *= sigma2;
        for (int i = 0; i < 3; ++i) {
          s.rotation_deg[i] = std::sqrt(std::max(0.0, pose_cov(i, i))) * 180.0 / M_PI;
          s.translation[i] = std::sqrt(std::max(0.0, pose_cov(3 + i, 3 + i)));
        }
        // Centre C = -R^T t: propagate with a central-difference Jacobian.
        Eigen::Matrix<double, 3, 6> jacobian;
        for (int k = 0; k < 6; ++k) {
          double r_plus[3] = {rotation[0], rotation[1], rotation[2]}, r_minus[3] = {rotation[0], rotation[1], rotation[2]};
          double t_plus[3] = {translation[0], translation[1], translation[2]}, t_minus[3] = {translation[0], translation[1], translation[2]};
          const double h = 1e-7;
          if (k < 3) {
            r_plus[k] += h;
            r_minus[k] -= h;
          } else {
            t_plus[k - 3] += h;
            t_minus[k - 3] -= h;
          }
          jacobian.col(k) = (CentreOf(r_plus, t_plus) - CentreOf(r_minus, t_minus)) / (2 * h);
        }
        const Eigen::Matrix3d centre_cov = jacobian * pose_cov * jacobian.transpose();
        for (int i = 0; i < 3; ++i) s.centre[i] = std::sqrt(std::max(0.0, centre_cov(i, i)));
      }
    }
  }

  camera->fx = intrinsics[0];
  camera->fy = square ? intrinsics[0] : intrinsics[1];
  camera->cx = intrinsics[2];
  camera->cy = intrinsics[3];
  camera->skew = intrinsics[4];
  camera->distortion.k1 = intrinsics[5];
  camera->distortion.k2 = intrinsics[6];
  *proj_from_world = Rigid3d(RotationFromAngleAxis(rotation), Vec3d(translation[0], translation[1], translation[2]));
  return outcome;
}

}  // namespace shaderlamps::internal
