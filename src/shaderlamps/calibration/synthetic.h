// Synthetic calibration rigs (library code, as COLMAP's scene/synthetic.h): a projector with
// real lens shift aimed at a built-in object, fiducials on the surface it lights, and the
// clicks a person would make: pixel noise and mis-clicks. Deterministic for a given seed.
#pragma once

#include <string>
#include <vector>

#include "shaderlamps/calibration/correspondence.h"
#include "shaderlamps/geometry/pinhole_camera.h"
#include "shaderlamps/geometry/ray_caster.h"
#include "shaderlamps/geometry/rigid3.h"

namespace shaderlamps {

struct SyntheticRigOptions {
  std::string object = "vase";  // a BuiltinObjectNames() entry
  int width = 1024, height = 768;
  double fx = 1800, fy = 1800, skew = 0;
  double cx = 512, cy = 700;  // lens shift: the axis lands near the bottom edge
  LensDistortion distortion;
  // Projector centre relative to the object's bounding-box centre, in units of its diagonal.
  Vec3d offset = Vec3d(-1.6, -2.4, 0.9);
  int num_fiducials = 20;
  // RMS magnitude (px) of the 2D click noise: each axis gets N(0, (noise / sqrt 2)²).
  double pixel_noise_px = 0.0;
  double outlier_fraction = 0.0;  // share of fiducials clicked 20-200 px off
  double outlier_min_px = 20.0, outlier_max_px = 200.0;
  double min_cos_theta = 0.35;  // only surface the projector sees well
  bool coplanar = false;        // wall_occluder only: fiducials on the wall's front plane
  unsigned seed = 1;
};

struct SyntheticRig {
  PinholeCamera camera;     // the true projector
  Rigid3d proj_from_world;  // the true pose
  std::vector<Correspondence> fiducials;  // as clicked
  std::vector<Vec2d> true_pixels;
  std::vector<char> is_outlier;
};

// Precondition: the object is a built-in name and the projector sees enough of it.
SyntheticRig MakeSyntheticRig(const SyntheticRigOptions& options);

struct ClickOptions {
  int num_fiducials = 20;
  double pixel_noise_px = 0.5;  // RMS magnitude of the 2D click noise
  int num_misclicks = 0;        // clicked 20-200 px off
  double min_cos_theta = 0.35;
  unsigned seed = 1;
};

// Fiducials a person would click for a given projector lighting `scene` (world frame):
// points on the surface the projector sees well, their exact pixels plus click noise, and
// some mis-clicks. Precondition: the projector sees enough of the scene.
std::vector<Correspondence> MakeFiducialClicks(const RayCaster& scene, const PinholeCamera& camera,
                                               const Rigid3d& proj_from_world, const ClickOptions& options);

}  // namespace shaderlamps
