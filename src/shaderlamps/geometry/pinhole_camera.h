// PinholeCamera: the intrinsics of a camera or projector (a projector is a camera in
// reverse). Frames: camera x right, y down, z forward. Pixels: origin at the top-left corner
// of the top-left pixel, so the centre of pixel (i, j) is (i + 0.5, j + 0.5).
//
//   normalised  x = X/Z, y = Y/Z
//   distorted   (Brown-Conrady, as OpenCV) r² = x² + y²
//               x_d = x (1 + k1 r² + k2 r⁴) + 2 p1 x y + p2 (r² + 2 x²)
//               y_d = y (1 + k1 r² + k2 r⁴) + p1 (r² + 2 y²) + 2 p2 x y
//   pixel       u = fx x_d + skew y_d + cx,  v = fy y_d + cy
#pragma once

#include <optional>

#include "shaderlamps/geometry/types.h"

namespace shaderlamps {

struct LensDistortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0;
  bool IsZero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0; }
  bool operator==(const LensDistortion&) const = default;
};

struct PinholeCamera {
  int width = 0, height = 0;  // pixels
  double fx = 1, fy = 1, skew = 0, cx = 0, cy = 0;
  LensDistortion distortion;

  bool operator==(const PinholeCamera&) const = default;

  // K = [[fx, skew, cx], [0, fy, cy], [0, 0, 1]].
  Mat3d K() const;
  // The same camera for its image scaled by `s` (fx, fy, skew, cx, cy times s; the
  // distortion, on normalised coordinates, unchanged), with the given size in pixels.
  PinholeCamera Scaled(double s, int new_width, int new_height) const;
  // Preconditions: K upper triangular with K(2,2) != 0 (normalised internally).
  static PinholeCamera FromK(const Mat3d& K, int width, int height);

  // Normalised image coordinates -> distorted normalised coordinates, and the inverse
  // (Newton iterations; exact when there is no distortion).
  Vec2d Distort(const Vec2d& normalized) const;
  Vec2d Undistort(const Vec2d& distorted) const;

  // Pixel of a point in the camera frame; std::nullopt if it is not in front (Z <= 0).
  std::optional<Vec2d> Project(const Vec3d& point_in_cam) const;
  // Direction in the camera frame (Z = 1) of the ray through `pixel`.
  Vec3d Unproject(const Vec2d& pixel) const;

  // True if the pixel position lies inside [0, width) x [0, height).
  bool InImage(const Vec2d& pixel) const {
    return pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < width && pixel.y() < height;
  }
};

}  // namespace shaderlamps
