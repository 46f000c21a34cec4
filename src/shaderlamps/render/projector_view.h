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

}  // namespace shaderlamps
