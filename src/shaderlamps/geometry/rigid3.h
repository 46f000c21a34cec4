// Rigid3d: a rotation and a translation mapping points of frame a to frame b, named by the
// frames it relates (`proj_from_world`, `world_from_object`): p_b = R p_a + t. Composition
// reads right to left: c_from_a = c_from_b * b_from_a.
#pragma once

#include <optional>

#include "shaderlamps/geometry/types.h"

namespace shaderlamps {

struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Vec3d translation = Vec3d::Zero();

  Rigid3d() = default;
  Rigid3d(const Eigen::Quaterniond& r, const Vec3d& t) : rotation(r.normalized()), translation(t) {}
  Rigid3d(const Mat3d& r, const Vec3d& t) : rotation(Eigen::Quaterniond(r).normalized()), translation(t) {}

  Vec3d operator*(const Vec3d& point_in_a) const { return rotation * point_in_a + translation; }
  Rigid3d operator*(const Rigid3d& a_from_x) const {
    return Rigid3d(rotation * a_from_x.rotation, rotation * a_from_x.translation + translation);
  }
  Rigid3d Inverse() const {
    const Eigen::Quaterniond inv = rotation.conjugate();
    return Rigid3d(inv, -(inv * translation));
  }
  Mat3d RotationMatrix() const { return rotation.toRotationMatrix(); }
  Mat34d ToMatrix3x4() const;
  Mat4d ToMatrix4() const;

  // The origin of frame a expressed in frame b's inverse: for cam_from_world, the camera
  // centre in world coordinates.
  Vec3d InverseOrigin() const { return -(rotation.conjugate() * translation); }

  // From a 4x4 (or top 3x4) matrix whose rotation block is orthonormal with det +1 within
  // `tolerance`; std::nullopt otherwise.
  static std::optional<Rigid3d> FromMatrix4(const Mat4d& m, double tolerance = 1e-6);
};

// cam_from_world for a camera at `eye` looking at `target`, computer-vision axes (x right,
// y down, z forward); `up` is the world direction that appears upwards in the image.
// Preconditions: eye != target, up not parallel to the viewing direction.
Rigid3d LookAt(const Vec3d& eye, const Vec3d& target, const Vec3d& up);

}  // namespace shaderlamps
