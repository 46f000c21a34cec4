#include "shaderlamps/geometry/pinhole_camera.h"

#include "shaderlamps/core/check.h"

namespace shaderlamps {

Mat3d PinholeCamera::K() const {
  Mat3d k;
  k << fx, skew, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

PinholeCamera PinholeCamera::FromK(const Mat3d& K, int width, int height) {
  SL_CHECK_MSG(K(2, 2) != 0 && K(1, 0) == 0 && K(2, 0) == 0 && K(2, 1) == 0,
               "K is not upper triangular");
  const Mat3d k = K / K(2, 2);
  PinholeCamera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = k(0, 0);
  camera.fy = k(1, 1);
  camera.skew = k(0, 1);
  camera.cx = k(0, 2);
  camera.cy = k(1, 2);
  return camera;
}

Vec2d PinholeCamera::Distort(const Vec2d& n) const {
  if (distortion.IsZero()) return n;
  const double x = n.x(), y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + distortion.k1 * r2 + distortion.k2 * r2 * r2;
  return {x * radial + 2 * distortion.p1 * x * y + distortion.p2 * (r2 + 2 * x * x),
          y * radial + distortion.p1 * (r2 + 2 * y * y) + 2 * distortion.p2 * x * y};
}

Vec2d PinholeCamera::Undistort(const Vec2d& distorted) const {
  if (distortion.IsZero()) return distorted;
  // Newton's method on f(n) = Distort(n) - distorted, starting at the distorted point.
  Vec2d n = distorted;
  const auto& d = distortion;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const double x = n.x(), y = n.y();
    const double r2 = x * x + y * y;
    const double radial = 1 + d.k1 * r2 + d.k2 * r2 * r2;
    const double dradial = d.k1 + 2 * d.k2 * r2;  // d radial / d r2
    const Vec2d residual = Distort(n) - distorted;
    if (residual.squaredNorm() < 1e-30) break;
    Eigen::Matrix2d j;
    j(0, 0) = radial + x * dradial * 2 * x + 2 * d.p1 * y + d.p2 * 6 * x;
    j(0, 1) = x * dradial * 2 * y + 2 * d.p1 * x + d.p2 * 2 * y;
    j(1, 0) = y * dradial * 2 * x + d.p1 * 2 * x + 2 * d.p2 * y;
    j(1, 1) = radial + y * dradial * 2 * y + d.p1 * 6 * y + 2 * d.p2 * x;
    n -= j.partialPivLu().solve(residual);
  }
  return n;
}

std::optional<Vec2d> PinholeCamera::Project(const Vec3d& point_in_cam) const {
  if (!(point_in_cam.z() > 0)) return std::nullopt;
  const Vec2d d = Distort(point_in_cam.head<2>() / point_in_cam.z());
  return Vec2d(fx * d.x() + skew * d.y() + cx, fy * d.y() + cy);
}

PinholeCamera PinholeCamera::Scaled(double s, int new_width, int new_height) const {
  PinholeCamera scaled = *this;
  scaled.width = new_width;
  scaled.height = new_height;
  scaled.fx *= s;
  scaled.fy *= s;
  scaled.skew *= s;
  scaled.cx *= s;
  scaled.cy *= s;
  return scaled;
}

Vec3d PinholeCamera::Unproject(const Vec2d& pixel) const {
  const double yd = (pixel.y() - cy) / fy;
  const double xd = (pixel.x() - cx - skew * yd) / fx;
  const Vec2d n = Undistort(Vec2d(xd, yd));
  return Vec3d(n.x(), n.y(), 1.0);
}

}  // namespace shaderlamps
