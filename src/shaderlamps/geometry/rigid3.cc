#include "shaderlamps/geometry/rigid3.h"

#include "shaderlamps/core/check.h"

namespace shaderlamps {

Mat34d Rigid3d::ToMatrix3x4() const {
  Mat34d m;
  m.leftCols<3>() = RotationMatrix();
  m.col(3) = translation;
  return m;
}

Mat4d Rigid3d::ToMatrix4() const {
  Mat4d m = Mat4d::Identity();
  m.topRows<3>() = ToMatrix3x4();
  return m;
}

std::optional<Rigid3d> Rigid3d::FromMatrix4(const Mat4d& m, double tolerance) {
  if (!m.allFinite()) return std::nullopt;
  const Mat3d r = m.topLeftCorner<3, 3>();
  if ((r.transpose() * r - Mat3d::Identity()).cwiseAbs().maxCoeff() > tolerance) return std::nullopt;
  if (std::abs(r.determinant() - 1.0) > tolerance) return std::nullopt;
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tolerance) return std::nullopt;
  return Rigid3d(r, m.topRightCorner<3, 1>());
}

Rigid3d LookAt(const Vec3d& eye, const Vec3d& target, const Vec3d& up) {
  const Vec3d forward = (target - eye);
  SL_CHECK_MSG(forward.norm() > 0, "LookAt: eye equals target");
  const Vec3d z = forward.normalized();
  Vec3d x = z.cross(up);  // right = forward x up; then y = z x x points down
  SL_CHECK_MSG(x.norm() > 1e-12 * up.norm(), "LookAt: up is parallel to the viewing direction");
  x.normalize();
  const Vec3d y = z.cross(x);
  Mat3d cam_from_world_rotation;
  cam_from_world_rotation.row(0) = x;
  cam_from_world_rotation.row(1) = y;
  cam_from_world_rotation.row(2) = z;
  return Rigid3d(cam_from_world_rotation, -(cam_from_world_rotation * eye));
}

}  // namespace shaderlamps
