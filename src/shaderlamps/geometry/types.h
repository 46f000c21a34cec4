// Eigen aliases used across geometry and above. Doubles for calibration and poses, floats for
// mesh storage (what the GPU and Embree consume).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace shaderlamps {

using Vec2d = Eigen::Vector2d;
using Vec3d = Eigen::Vector3d;
using Vec4d = Eigen::Vector4d;
using Vec2f = Eigen::Vector2f;
using Vec3f = Eigen::Vector3f;
using Vec3i = Eigen::Vector3i;
using Mat3d = Eigen::Matrix3d;
using Mat4d = Eigen::Matrix4d;
using Mat34d = Eigen::Matrix<double, 3, 4>;
using Box3d = Eigen::AlignedBox3d;

}  // namespace shaderlamps
