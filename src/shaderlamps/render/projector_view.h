// The one conversion from the computer-vision camera (x right, y down, z forward; pixel
// origin at the top-left corner of the top-left pixel) to OpenGL (x right, y up, -z forward,
// NDC in [-1, 1], window origin bottom-left). With the viewport (0, 0, width, height), a
// world point lands at window position (u, height - v) where (u, v) = PinholeCamera::Project
// of it (lens distortion excluded: frames are pre-distorted in the encoding pass). Images
// read back from GL are flipped to row 0 = top in ReadTexture (renderer.cc), the one place.
#pragma once

#include "shaderlamps/geometry/pinhole_camera.h"
#include "shaderlamps/geometry/rigid3.h"

namespace shaderlamps {

struct GlCameraMatrices {
  Mat4d view;        // GL eye from world
  Mat4d projection;  // clip from GL eye
  Mat4d ClipFromWorld() const { return projection * view; }
};

// Preconditions: 0 < near < far (metres along the optical axis).
GlCameraMatrices MakeGlCameraMatrices(const PinholeCamera& camera, const Rigid3d& cam_from_world,
                                      double near, double far);

// Near and far planes that enclose `bounds` as seen by the camera (with margins); near is at
// least 1 mm.
void DepthRangeForBounds(const Rigid3d& cam_from_world, const Box3d& bounds, double* near, double* far);

// The matrix taking window position (x, y, 1) (GL origin, pixel centres at + 0.5) to the
// world direction of the camera's ray through it, scaled to unit depth along the optical
// axis: the point at camera-frame depth z is the camera centre + z * (matrix * (x, y, 1)).
// Window (x, y) is the camera's pixel (x, height - y); lens distortion excluded.
Mat3d WorldRayFromWindow(const PinholeCamera& camera, const Rigid3d& cam_from_world);

// A rectangle of window pixels, GL origin (bottom-left), as glScissor takes it.
struct WindowRect {
  int x = 0, y = 0, width = 0, height = 0;
  bool operator==(const WindowRect&) const = default;
};

// The window rectangle holding every pixel on which a point of `bounds` lands through the
// pinhole camera (lens distortion excluded, as for the matrices above), with a pixel of margin,
// clipped to the frame; the whole frame when a corner of the box is not in front of the
// camera; width or height 0 when the box lands outside the frame.
WindowRect WindowRectOfBounds(const PinholeCamera& camera, const Rigid3d& cam_from_world, const Box3d& bounds);

}  // namespace shaderlamps
