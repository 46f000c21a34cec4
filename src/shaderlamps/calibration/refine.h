// Nonlinear refinement of a projector's intrinsics and pose with Ceres (internal to
// calibration/). Parameters: [fx, fy, cx, cy, skew, k1, k2] and angle-axis + translation.
#pragma once

#include <vector>

#include <ceres/rotation.h>

#include "shaderlamps/calibration/calibrate.h"

namespace shaderlamps::internal {

struct RefineSettings {
  bool fix_intrinsics = false;
  bool fix_skew = false;
  bool fix_aspect_ratio = false;  // fy = fx
  bool fix_principal_point = false;
  bool estimate_distortion = false;
  double cauchy_scale_px = 0;  // 0: plain squared loss
  int max_iterations = 200;
  bool compute_stddev = false;
};

struct RefineOutcome {
  int iterations = 0;
  bool converged = false;
  ParameterStddev stddev;
};

// Refines `camera` and `proj_from_world` in place over the given correspondences.
RefineOutcome RefineProjector(const std::vector<Correspondence>& fiducials,
                              const RefineSettings& settings, PinholeCamera* camera,
                              Rigid3d* proj_from_world);

// The reprojection residual as a templated functor, exposed for the gradient check test.
// Parameters: intrinsics[7] = fx, fy, cx, cy, skew, k1, k2; rotation[3] angle-axis;
// translation[3].
struct ReprojectionResidual {
  Vec3d point_in_world;
  Vec2d pixel;
  double weight = 1;
  bool square_pixels = false;  // use fx for fy

  template <typename T>
  bool operator()(const T* intrinsics, const T* rotation, const T* translation, T* residual) const {
    const T point[3] = {T(point_in_world.x()), T(point_in_world.y()), T(point_in_world.z())};
    T p[3];
    ceres::AngleAxisRotatePoint(rotation, point, p);
    for (int i = 0; i < 3; ++i) p[i] += translation[i];
    // Same model as PinholeCamera::Project (radial k1, k2; tangential not estimated).
    const T x = p[0] / p[2], y = p[1] / p[2];
    const T r2 = x * x + y * y;
    const T radial = T(1) + intrinsics[5] * r2 + intrinsics[6] * r2 * r2;
    const T xd = x * radial, yd = y * radial;
    const T& fx = intrinsics[0];
    const T fy = square_pixels ? intrinsics[0] : intrinsics[1];
    residual[0] = T(weight) * (fx * xd + intrinsics[4] * yd + intrinsics[2] - T(pixel.x()));
    residual[1] = T(weight) * (fy * yd + intrinsics[3] - T(pixel.y()));
    return true;
  }
};

}  // namespace shaderlamps::internal
