// The digital twin (DESIGN.md §2): what a viewer camera sees when the *true* projectors show
// the frames the system produced onto the physical objects, computed by ray casting on the
// CPU (Embree), a code path independent of the GL renderer; only the formulas of shading/
// are shared. Light transport per viewer pixel (optionally supersampled):
//   - the physical surface point x (normal n, reflectance k_u);
//   - for each true projector p: x's pixel through p's true camera (lens distortion too),
//     the frame's drive value there (each pixel a small square of light: the pixel that holds
//     the projection), the true response (gain, black level, gamma or LUT) times I_max and an
//     optional vignetting fall-off, a shadow ray to p's centre, E_p = I cos(theta) / d^2;
//     pixels with drive 0 still emit the black level, so black light covers each frustum;
//   - L = k_u / pi (sum_p E_p + E_ambient + E_indirect), E_indirect by Monte Carlo with
//     cosine-weighted bounces and next-event estimation towards the projectors (a fixed seed
//     per pixel, so images are reproducible);
//   - the camera's exposure scales L into image values.
// The target is the virtual appearance seen from the same viewer: shading/ShadeVirtual with
// the viewer as the shading view and ray-cast virtual shadows, at the global brightness s.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "shaderlamps/geometry/pinhole_camera.h"
#include "shaderlamps/geometry/ray_caster.h"
#include "shaderlamps/image/image.h"
#include "shaderlamps/shading/appearance.h"

namespace shaderlamps {

struct TrueProjector {
  std::string name;
  PinholeCamera camera;  // true intrinsics, with distortion
  Rigid3d proj_from_world;
  ProjectorResponse response;  // true gain per channel, black level, curve, I_max
  // Irradiance fall-off towards the image corners: factor cos^vignetting of the ray's angle
  // to the optical axis (0 = none; real lenses are about 1-4).
  double vignetting = 0.0;
  const Image16* frame = nullptr;  // drive values (65535 = full), the projector's resolution
};

struct SimulatedCamera {
  PinholeCamera camera;
  Rigid3d cam_from_world;
  double exposure = 1.0;  // image value = exposure * radiance
};

struct SimulationOptions {
  int supersampling = 1;       // k x k rays per pixel
  int bounces = 0;             // interreflection bounces (0 = direct light only)
  int samples_per_pixel = 16;  // Monte Carlo paths per pixel sample for the bounces
  Vec3d ambient_irradiance = Vec3d::Zero();  // W/m² on every surface (room light)
  uint64_t seed = 1;
  int num_threads = 0;
};

// The physical scene as the simulator sees it: meshes in the world frame in one RayCaster
// (mesh id i has reflectance[i], or per channel the texture reflectance_textures[i] at the
// hit's UV where that is set).
struct SimulationScene {
  const RayCaster* caster = nullptr;
  std::vector<double> reflectance;
  std::vector<std::shared_ptr<const ImageF>> reflectance_textures;  // empty, or one per mesh (null: constant)
};

struct SimulationResult {
  ImageF image;         // linear RGB, exposure applied
  Image8 object_mask;   // 1 where the viewer sees an object
  Image8 lit_mask;      // 1 where some projector's light (above its black level) arrives
  ImageF depth;         // distance along the viewing ray, +inf where no hit
};

SimulationResult SimulatePerceived(const SimulationScene& scene, const std::vector<TrueProjector>& projectors,
                                   const SimulatedCamera& viewer, const SimulationOptions& options);

// Irradiance (W/m², per channel) at a surface point from the projectors directly, plus
// `bounces` of interreflection estimated with `samples` paths from `rng_state`.
Vec3d IrradianceAt(const SimulationScene& scene, const std::vector<TrueProjector>& projectors, const Vec3d& point,
                   const Vec3d& normal, int bounces, int samples, const Vec3d& ambient_irradiance, uint64_t* rng_state);

struct TargetOptions {
  double brightness = 1.0;  // the system's global s
  int supersampling = 1;
  int num_threads = 0;
};

// The intended appearance: `appearance.materials[mesh id]` for each mesh of the scene's
// caster; viewer.cam_from_world's centre is the shading view.
ImageF RenderTarget(const SimulationScene& scene, const ResolvedAppearance& appearance,
                    const SimulatedCamera& viewer, const TargetOptions& options);

}  // namespace shaderlamps
