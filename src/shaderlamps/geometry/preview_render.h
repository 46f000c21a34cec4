// A CPU preview of a mesh by ray casting (one ray per pixel through the pixel centre): base
// colour per material group (a texture sampled at the hit's UV, or a flat colour) times a
// Lambert key light and a headlight. For looking at objects, not for measuring anything:
// the digital twin (simulate/) is the physically based renderer.
#pragma once

#include <map>
#include <string>

#include "shaderlamps/geometry/pinhole_camera.h"
#include "shaderlamps/geometry/triangle_mesh.h"
#include "shaderlamps/image/image.h"

namespace shaderlamps {

struct PreviewOptions {
  Vec3d background = Vec3d(0.02, 0.02, 0.025);  // linear RGB
  Vec3d key_light_direction = Vec3d(-0.4, 0.3, -0.85);  // travel direction, world
  int num_threads = 0;
};

// Linear RGB image of `mesh` seen by `camera` at `cam_from_world`. `textures` maps material
// names to linear RGB textures (bilinear, repeating); other groups are light grey.
ImageF RenderPreview(const TriangleMesh& mesh, const PinholeCamera& camera,
                     const Rigid3d& cam_from_world,
                     const std::map<std::string, ImageF>& textures = {},
                     const PreviewOptions& options = {});

// A camera that frames the whole bounding box from a three-quarter view.
void FramePreviewCamera(const Box3d& bounds, int width, int height, PinholeCamera* camera,
                        Rigid3d* cam_from_world);

}  // namespace shaderlamps
