// 3x4 projection matrices P ~ K [R | t] (Hartley & Zisserman §6.1): composition from
// intrinsics and pose, and decomposition by RQ into K with positive focal lengths and
// K(2,2) = 1, and a proper rotation (det R = +1). P is defined up to scale, including sign.
#pragma once

#include <optional>

#include "shaderlamps/geometry/rigid3.h"

namespace shaderlamps {

// P = K · cam_from_world[0:3, :].
Mat34d ComposeProjectionMatrix(const Mat3d& K, const Rigid3d& cam_from_world);

struct DecomposedProjection {
  Mat3d K;                  // upper triangular, K(0,0) > 0, K(1,1) > 0, K(2,2) = 1
  Rigid3d cam_from_world;   // det R = +1
};

// RQ decomposition of P. Returns std::nullopt if the left 3x3 block is singular (rank < 3)
// or P is not finite.
std::optional<DecomposedProjection> DecomposeProjectionMatrix(const Mat34d& P);

// The camera centre C with P C = 0 (affine); std::nullopt if the centre is at infinity.
std::optional<Vec3d> ProjectionCenter(const Mat34d& P);

// Pixel of a world point through P (homogeneous division); std::nullopt if behind (w <= 0
// for a P normalised so that det(P[:, :3]) > 0).
std::optional<Vec2d> ProjectWithMatrix(const Mat34d& P, const Vec3d& point_in_world);

}  // namespace shaderlamps
