#include "shaderlamps/render/projector_view.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "shaderlamps/core/check.h"

namespace shaderlamps {

GlCameraMatrices MakeGlCameraMatrices(const PinholeCamera& camera, const Rigid3d& cam_from_world,
                                      double near, double far) {
  SL_CHECK(near > 0 && far > near);
  GlCameraMatrices m;
  // GL eye = diag(1, -1, -1) * camera frame.
  Mat4d flip = Mat4d::Identity();
  flip(1, 1) = flip(2, 2) = -1;
  m.view = flip * cam_from_world.ToMatrix4();
  // u = fx x/z + s y/z + cx and v = fy y/z + cy in camera coordinates, written in eye
  // coordinates (x_c = x_e, y_c = -y_e, z_c = -z_e = w_clip) and mapped to NDC
  // x = 2u/W - 1, y = 1 - 2v/H.
  const double w = camera.width, h = camera.height;
  m.projection = Mat4d::Zero();
  m.projection(0, 0) = 2 * camera.fx / w;
  m.projection(0, 1) = -2 * camera.skew / w;
  m.projection(0, 2) = 1 - 2 * camera.cx / w;
  m.projection(1, 1) = 2 * camera.fy / h;
  m.projection(1, 2) = 2 * camera.cy / h - 1;
  m.projection(2, 2) = -(far + near) / (far - near);
  m.projection(2, 3) = -2 * far * near / (far - near);
  m.projection(3, 2) = -1;
  return m;
}

void DepthRangeForBounds(const Rigid3d& cam_from_world, const Box3d& bounds, double* near, double* far) {
  double lo = 1e300, hi = -1e300;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3d p = bounds.corner(static_cast<Box3d::CornerType>(corner));
    const double z = (cam_from_world * p).z();
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  *far = std::max(hi * 1.05, 1e-2);
  *near = std::clamp(lo * 0.9, 1e-3, *far * 0.5);
}

Mat3d WorldRayFromWindow(const PinholeCamera& camera, const Rigid3d& cam_from_world) {
  Mat3d pixel_from_window;
  pixel_from_window << 1, 0, 0, 0, -1, camera.height, 0, 0, 1;
  return cam_from_world.RotationMatrix().transpose() * camera.K().inverse() * pixel_from_window;
}

WindowRect WindowRectOfBounds(const PinholeCamera& camera, const Rigid3d& cam_from_world, const Box3d& bounds) {
  const int w = camera.width, h = camera.height;
  const WindowRect whole{0, 0, w, h};
  if (bounds.isEmpty()) return whole;
  // The box's projection lies in the convex hull of its corners' projections.
  const Mat3d K = camera.K();
  double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3d p = cam_from_world * bounds.corner(static_cast<Box3d::CornerType>(corner));
    if (!(p.z() > 0)) return whole;
    const Vec3d q = K * (p / p.z());
    u0 = std::min(u0, q.x());
    u1 = std::max(u1, q.x());
    v0 = std::min(v0, q.y());
    v1 = std::max(v1, q.y());
  }
  // Window row y is the camera's v = h - y.
  const auto clamp = [](double x, int hi) { return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(hi))); };
  const int x0 = clamp(std::floor(u0) - 1, w), x1 = clamp(std::ceil(u1) + 1, w);
  const int y0 = clamp(std::floor(h - v1) - 1, h), y1 = clamp(std::ceil(h - v0) + 1, h);
  return {x0, y0, std::max(x1 - x0, 0), std::max(y1 - y0, 0)};
}

}  // namespace shaderlamps
