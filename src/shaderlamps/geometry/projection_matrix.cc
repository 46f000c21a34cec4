#include "shaderlamps/geometry/projection_matrix.h"

#include <Eigen/LU>
#include <Eigen/QR>

namespace shaderlamps {

Mat34d ComposeProjectionMatrix(const Mat3d& K, const Rigid3d& cam_from_world) {
  return K * cam_from_world.ToMatrix3x4();
}

std::optional<DecomposedProjection> DecomposeProjectionMatrix(const Mat34d& P_in) {
  if (!P_in.allFinite()) return std::nullopt;
  Mat34d P = P_in / P_in.norm();
  Mat3d M = P.leftCols<3>();
  const double det = M.determinant();
  if (!(std::abs(det) > 1e-14)) return std::nullopt;
  // P and -P are the same camera; choose the sign that puts points in front at w > 0.
  if (det < 0) {
    P = -P;
    M = -M;
  }
  // RQ via QR of the row-reversed transpose: with J the exchange matrix,
  // (J M)^T = Q R  =>  M = (J R^T J) (J Q^T), upper triangular times orthogonal.
  Mat3d J = Mat3d::Zero();
  J(0, 2) = J(1, 1) = J(2, 0) = 1;
  const Eigen::HouseholderQR<Mat3d> qr((J * M).transpose());
  const Mat3d Q = qr.householderQ();
  const Mat3d R_upper = qr.matrixQR().triangularView<Eigen::Upper>();
  Mat3d K = J * R_upper.transpose() * J;
  Mat3d R = J * Q.transpose();
  // Make the diagonal of K positive: K D D R with D = diag(sign(K_ii)).
  const Mat3d D = K.diagonal().cwiseSign().asDiagonal();
  K = K * D;
  R = D * R;
  if (R.determinant() < 0) return std::nullopt;  // cannot happen for det(M) > 0
  const Vec3d t = K.inverse() * P.col(3);
  const double scale = K(2, 2);
  DecomposedProjection result;
  result.K = K / scale;
  result.K(1, 0) = result.K(2, 0) = result.K(2, 1) = 0;
  result.cam_from_world = Rigid3d(R, t);
  return result;
}

std::optional<Vec3d> ProjectionCenter(const Mat34d& P) {
  const Mat3d M = P.leftCols<3>();
  const Eigen::FullPivLU<Mat3d> lu(M);
  if (!lu.isInvertible()) return std::nullopt;
  return -(lu.solve(P.col(3)));
}

std::optional<Vec2d> ProjectWithMatrix(const Mat34d& P, const Vec3d& point_in_world) {
  const Vec3d h = P * point_in_world.homogeneous();
  if (!(h.z() > 0)) return std::nullopt;
  return h.head<2>() / h.z();
}

}  // namespace shaderlamps
