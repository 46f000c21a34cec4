#include "shaderlamps/calibration/dlt.h"

#include <cmath>

#include <Eigen/SVD>
#include <fmt/format.h>

namespace shaderlamps {

Vec3d PointSpread(const std::vector<Vec3d>& points) {
  if (points.empty()) return Vec3d::Zero();
  Vec3d mean = Vec3d::Zero();
  for (const Vec3d& p : points) mean += p;
  mean /= double(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Vec3d& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(scatter);
  const Vec3d s = svd.singularValues().cwiseSqrt();
  return s(0) > 0 ? Vec3d(s / s(0)) : Vec3d::Zero();
}

Vec2d PixelSpread(const std::vector<Vec2d>& pixels) {
  if (pixels.empty()) return Vec2d::Zero();
  Vec2d mean = Vec2d::Zero();
  for (const Vec2d& p : pixels) mean += p;
  mean /= double(pixels.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Vec2d& p : pixels) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(scatter);
  const Vec2d s = svd.singularValues().cwiseSqrt();
  return s(0) > 0 ? Vec2d(s / s(0)) : Vec2d::Zero();
}

DltResult EstimateProjectionMatrixDlt(const std::vector<Correspondence>& correspondences,
                                      const DltOptions& options) {
  DltResult result;
  std::vector<Vec3d> points;
  std::vector<Vec2d> pixels;
  std::vector<double> weights;
  for (const Correspondence& c : correspondences) {
    if (!(c.weight > 0)) continue;
    points.push_back(c.point_in_world);
    pixels.push_back(c.pixel);
    weights.push_back(c.weight);
  }
  const size_t n = points.size();
  if (n < 6) {
    result.failure = fmt::format("no solution, because there are {} correspondences and DLT needs at least 6", n);
    return result;
  }
  const Vec3d point_spread = PointSpread(points);
  const Vec2d pixel_spread = PixelSpread(pixels);
  result.point_spread_ratio = point_spread(2);
  result.pixel_spread_ratio = pixel_spread(1);
  if (point_spread(1) < options.min_spread_ratio) {
    result.failure = fmt::format("no solution, because the 3D points lie (nearly) on a line (spread ratio sigma2/sigma1 = {:.2g} < {:.2g})", point_spread(1), options.min_spread_ratio);
    return result;
  }
  if (point_spread(2) < options.min_spread_ratio) {
    result.failure = fmt::format("no solution, because the 3D points lie (nearly) on a plane (spread ratio sigma3/sigma1 = {:.2g} < {:.2g}); use pose-only calibration with known intrinsics", point_spread(2), options.min_spread_ratio);
    return result;
  }
  if (pixel_spread(1) < options.min_spread_ratio) {
    result.failure = fmt::format("no solution, because the pixels lie (nearly) on a line (spread ratio sigma2/sigma1 = {:.2g} < {:.2g})", pixel_spread(1), options.min_spread_ratio);
    return result;
  }

  // Normalising similarities T (pixels) and U (points).
  Vec2d pixel_mean = Vec2d::Zero();
  Vec3d point_mean = Vec3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    pixel_mean += pixels[i];
    point_mean += points[i];
  }
  pixel_mean /= double(n);
  point_mean /= double(n);
  double pixel_distance = 0, point_distance = 0;
  for (size_t i = 0; i < n; ++i) {
    pixel_distance += (pixels[i] - pixel_mean).norm();
    point_distance += (points[i] - point_mean).norm();
  }
  const double pixel_scale = std::sqrt(2.0) * double(n) / pixel_distance;
  const double point_scale = std::sqrt(3.0) * double(n) / point_distance;
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  T(0, 0) = T(1, 1) = pixel_scale;
  T.block<2, 1>(0, 2) = -pixel_scale * pixel_mean;
  Eigen::Matrix4d U = Eigen::Matrix4d::Identity();
  U.topLeftCorner<3, 3>() *= point_scale;
  U.block<3, 1>(0, 3) = -point_scale * point_mean;

  // Two rows per correspondence (H&Z eq. 7.2).
  Eigen::MatrixXd A(2 * n, 12);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector4d X = U * points[i].homogeneous();
    const Vec2d x = (T * pixels[i].homogeneous()).head<2>();
    const double w = weights[i];
    A.row(2 * i) << Eigen::RowVector4d::Zero(), -X.transpose(), x.y() * X.transpose();
    A.row(2 * i + 1) << X.transpose(), Eigen::RowVector4d::Zero(), -x.x() * X.transpose();
    A.row(2 * i) *= w;
    A.row(2 * i + 1) *= w;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  if (s(10) <= 0 || (s(10) - s(11)) / s(10) < 1e-9) {
    result.failure = "no solution, because the correspondences do not determine P (two smallest singular values of the DLT system coincide)";
    return result;
  }
  const Eigen::VectorXd p = svd.matrixV().col(11);
  Mat34d P_normalised;
  P_normalised << p.segment<4>(0).transpose(), p.segment<4>(4).transpose(), p.segment<4>(8).transpose();
  Mat34d P = T.inverse() * P_normalised * U;
  P /= P.norm();
  const double det = P.leftCols<3>().determinant();
  if (!P.allFinite() || std::abs(det) < 1e-14) {
    result.failure = "no solution, because the estimated P has a singular left 3x3 block (the camera centre is at infinity)";
    return result;
  }
  if (det < 0) P = -P;
  result.P = P;
  return result;
}

}  // namespace shaderlamps
