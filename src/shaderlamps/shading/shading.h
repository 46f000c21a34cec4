// The reference formulas of shader lamps on the CPU (DESIGN.md §6, paper §3-4). The GLSL in
// render/shaders mirrors these line by line, and the digital twin (simulate/) uses them, so
// there is one source of truth for each formula. Linear RGB, world frame, metres, W/sr.
//
// Virtual appearance (the *shading view* is the tracked viewer, not the projector):
//   L = ambient * albedo
//     + sum_lights visibility * E_l * max(0, n.l) * (albedo / pi + specular * (s + 8) / (8 pi) * max(0, n.h)^s)
// with E_l = I / d^2 for a point light at distance d, E_l = E for a directional light,
// E_l = I c / d^2 for a spot light (c its SpotConeFactor), l the direction to the light,
// h = normalise(l + v), v the direction to the viewer.
//
// Radiance adjustment (paper Eq. 4): to make a surface of reflectance k_u at distance d send
// L towards the viewer, projector p must emit the radiant intensity
//   I = L * pi * d^2 / (k_u * cos theta_p),   0 where theta_p > theta_max or shadowed,
// and its linear value is v = w_p * s * I / (I_max * g_c) (blend weight w_p, global scale s,
// maximum intensity I_max, channel gain g_c).
//
// Projector response: linear value v (emitted fraction of I_max * g_c) and drive value d:
//   v = b + (1 - b) * r(d),  r(d) = d^gamma or the LUT,  b the black level.
#pragma once

#include <vector>

#include "shaderlamps/geometry/types.h"
#include "shaderlamps/scene/project.h"

namespace shaderlamps {

inline constexpr double kPi = 3.14159265358979323846;

struct SurfaceMaterial {
  Vec3d albedo = Vec3d::Constant(0.8);  // base colour times texture
  Vec3d specular = Vec3d::Zero();
  double shininess = 32.0;
};

// One virtual light as seen from a surface point.
struct LightAtPoint {
  Vec3d direction_to_light = Vec3d::UnitZ();  // unit
  Vec3d irradiance = Vec3d::Zero();           // E_l on a surface facing the light, W/m²
  double visibility = 1.0;                    // 1 lit, 0 in shadow, between at soft edges
};

// E_l and the direction for `light` at `point`.
LightAtPoint EvaluateLight(const VirtualLight& light, const Vec3d& point, double visibility);

// A spot light's fall-off about its axis, glTF KHR_lights_punctual's (also Filament's):
//   c = clamp(cos_angle * scale + offset, 0, 1)^2,
//   scale = 1 / (cos inner - cos outer), offset = -cos outer * scale,
// cos_angle between the axis and the direction from the light to the point: 1 within the
// inner cone, 0 beyond the outer, the square of a linear ramp in cos_angle between. The ramp
// is at least kMinSpotConeRamp wide in cos_angle (VirtualLight keeps inner < outer).
// frame.frag takes scale and offset as they are here.
inline constexpr double kMinSpotConeRamp = 1e-6;
struct SpotCone {
  double scale = 1.0, offset = 0.0;
};
SpotCone SpotConeOf(const VirtualLight& light);
// c for unit `axis` and unit `direction_from_light`.
double SpotConeFactor(const SpotCone& cone, const Vec3d& axis, const Vec3d& direction_from_light);

// Virtual radiance leaving `point` towards `viewer_position` (the shading view).
Vec3d ShadeVirtual(const Vec3d& point, const Vec3d& normal, const Vec3d& viewer_position,
                   const SurfaceMaterial& material, const std::vector<LightAtPoint>& lights,
                   const Vec3d& ambient);

// cos theta_p between the physical normal and the direction to the projector centre.
double CosTheta(const Vec3d& point, const Vec3d& normal, const Vec3d& projector_centre);

// The radiant intensity (W/sr, per channel) the projector must send to `point` so that it
// shows `radiance`; zero when cos theta < cos(theta_max). Precondition: 0 < k_u <= 1.
Vec3d RequiredIntensity(const Vec3d& radiance, const Vec3d& point, const Vec3d& normal,
                        const Vec3d& projector_centre, double reflectance, double cos_theta_max);

// Linear value v per channel for a required intensity (before the response).
Vec3d LinearValue(const Vec3d& intensity, double weight, double brightness_scale,
                  const ProjectorResponse& response);

// The response: linear value (emitted fraction) <-> drive value, per channel c in 0..2.
// Encode clamps: values below the black level give drive 0, above 1 give drive 1.
double EncodeDrive(double linear_value, int channel, const ProjectorResponse& response);
double DecodeDrive(double drive, int channel, const ProjectorResponse& response);

// The irradiance (W/m², per channel) a projector pixel of drive `drive` puts on a surface at
// distance d with cos theta, for a projector of the given response: E = I_max g v cos / d^2.
Vec3d IrradianceFromDrive(const Vec3d& drive, double distance, double cos_theta,
                          const ProjectorResponse& response);

// Global brightness s from the unscaled linear values (s = 1) of all lit pixels of all
// projectors: the `percentile` (e.g. 99.9) of them is mapped to 1. Returns 1 if there are none.
double AutomaticBrightnessScale(std::vector<double> unscaled_values, double percentile);

}  // namespace shaderlamps
