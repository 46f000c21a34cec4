// Coverage: what each pixel of a projector lights, as plain data for blending/. Produced
// here by ray casting on the CPU (Embree, through geometry/RayCaster) and later by the GL
// coverage pass in render/; the two producers check each other.
//
// A pixel is *lit* when its ray through the pixel centre hits the object on a surface facing
// the projector with theta_p <= theta_max (paper §4.2: more oblique surfaces are not lit).
#pragma once

#include <cstdint>
#include <vector>

#include "shaderlamps/geometry/pinhole_camera.h"
#include "shaderlamps/geometry/ray_caster.h"
#include "shaderlamps/geometry/rigid3.h"

namespace shaderlamps {

struct Coverage {
  int width = 0, height = 0;
  std::vector<Vec3f> point_in_world;   // surface point (valid where hit)
  std::vector<Vec3f> normal_in_world;  // unit physical normal (interpolated vertex normals)
  std::vector<float> depth;            // z in the projector frame, metres; +inf where no hit
  std::vector<int> object_id;          // RayCaster mesh id, -1 where no hit
  std::vector<int> triangle;           // triangle index, -1 where no hit
  std::vector<int> material_id;        // material group of the triangle, -1 where no hit
  std::vector<Vec2f> uv;               // texture coordinates at the point
  std::vector<float> cos_theta;        // n . (c_p - x) / |c_p - x|
  std::vector<uint8_t> lit;

  size_t Index(int x, int y) const { return size_t(y) * width + x; }
  bool Hit(size_t i) const { return object_id[i] >= 0; }
  size_t NumLit() const;
};

struct CoverageOptions {
  double theta_max_deg = 60.0;
  int num_threads = 0;
};

// Casts one ray per pixel centre of the projector (with its lens distortion) into `scene`.
Coverage ComputeCoverageRayCast(const RayCaster& scene, const PinholeCamera& camera,
                                const Rigid3d& proj_from_world, const CoverageOptions& options = {});

}  // namespace shaderlamps
