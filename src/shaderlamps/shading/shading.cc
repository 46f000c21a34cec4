#include "shaderlamps/shading/shading.h"

#include <algorithm>
#include <cmath>

#include "shaderlamps/core/check.h"

namespace shaderlamps {

LightAtPoint EvaluateLight(const VirtualLight& light, const Vec3d& point, double visibility) {
  LightAtPoint at;
  at.visibility = visibility;
  if (light.IsPositional()) {
    const Vec3d to_light = light.position - point;
    const double d2 = std::max(to_light.squaredNorm(), 1e-12);
    at.direction_to_light = to_light / std::sqrt(d2);
    at.irradiance = light.intensity / d2;
    if (light.type == VirtualLight::Type::kSpot) {
      at.irradiance *= SpotConeFactor(SpotConeOf(light), light.direction.normalized(), -at.direction_to_light);
    }
  } else {
    at.direction_to_light = -light.direction.normalized();
    at.irradiance = light.intensity;
  }
  return at;
}

SpotCone SpotConeOf(const VirtualLight& light) {
  const double cos_outer = std::cos(light.outer_cone_deg * kPi / 180.0);
  const double cos_inner = std::cos(light.inner_cone_deg * kPi / 180.0);
  SpotCone cone;
  cone.scale = 1.0 / std::max(cos_inner - cos_outer, kMinSpotConeRamp);
  cone.offset = -cos_outer * cone.scale;
  return cone;
}

double SpotConeFactor(const SpotCone& cone, const Vec3d& axis, const Vec3d& direction_from_light) {
  const double t = std::clamp(axis.dot(direction_from_light) * cone.scale + cone.offset, 0.0, 1.0);
  return t * t;
}

Vec3d ShadeVirtual(const Vec3d& point, const Vec3d& normal, const Vec3d& viewer_position,
                   const SurfaceMaterial& material, const std::vector<LightAtPoint>& lights,
                   const Vec3d& ambient) {
  Vec3d radiance = ambient.cwiseProduct(material.albedo);
  const Vec3d to_viewer = (viewer_position - point).normalized();
  const double specular_norm = (material.shininess + 8.0) / (8.0 * kPi);
  for (const LightAtPoint& light : lights) {
    const double n_dot_l = normal.dot(light.direction_to_light);
    if (n_dot_l <= 0 || light.visibility <= 0) continue;
    const Vec3d half = (light.direction_to_light + to_viewer).normalized();
    const double n_dot_h = std::max(0.0, normal.dot(half));
    const Vec3d brdf = material.albedo / kPi + material.specular * (specular_norm * std::pow(n_dot_h, material.shininess));
    radiance += light.visibility * n_dot_l * brdf.cwiseProduct(light.irradiance);
  }
  return radiance;
}

double CosTheta(const Vec3d& point, const Vec3d& normal, const Vec3d& projector_centre) {
  return normal.dot((projector_centre - point).normalized());
}

Vec3d RequiredIntensity(const Vec3d& radiance, const Vec3d& point, const Vec3d& normal,
                        const Vec3d& projector_centre, double reflectance, double cos_theta_max) {
  SL_CHECK(reflectance > 0 && reflectance <= 1);
  const double cos_theta = CosTheta(point, normal, projector_centre);
  if (cos_theta < cos_theta_max || cos_theta <= 0) return Vec3d::Zero();
  const double d2 = (projector_centre - point).squaredNorm();
  return radiance * (kPi * d2 / (reflectance * cos_theta));
}

Vec3d LinearValue(const Vec3d& intensity, double weight, double brightness_scale,
                  const ProjectorResponse& response) {
  return (weight * brightness_scale / response.max_intensity) * intensity.cwiseQuotient(response.gain);
}

double EncodeDrive(double linear_value, int channel, const ProjectorResponse& response) {
  const double b = response.black_level;
  const double r = std::clamp((linear_value - b) / (1.0 - b), 0.0, 1.0);
  if (response.lut.empty()) return std::pow(r, 1.0 / response.gamma);
  // Invert the monotone LUT by linear interpolation between its rows.
  const auto& lut = response.lut;
  const size_t n = lut.size();
  if (r <= lut.front()[channel]) return 0.0;
  if (r >= lut.back()[channel]) return 1.0;
  size_t hi = 1;
  while (hi < n - 1 && lut[hi][channel] < r) ++hi;
  const double r0 = lut[hi - 1][channel], r1 = lut[hi][channel];
  const double t = r1 > r0 ? (r - r0) / (r1 - r0) : 0.0;
  return (double(hi - 1) + t) / double(n - 1);
}

double DecodeDrive(double drive, int channel, const ProjectorResponse& response) {
  const double d = std::clamp(drive, 0.0, 1.0);
  double r;
  if (response.lut.empty()) {
    r = std::pow(d, response.gamma);
  } else {
    const auto& lut = response.lut;
    const double x = d * double(lut.size() - 1);
    const size_t i = std::min(static_cast<size_t>(x), lut.size() - 2);
    const double t = x - double(i);
    r = lut[i][channel] * (1 - t) + lut[i + 1][channel] * t;
  }
  return response.black_level + (1.0 - response.black_level) * r;
}

Vec3d IrradianceFromDrive(const Vec3d& drive, double distance, double cos_theta,
                          const ProjectorResponse& response) {
  Vec3d e;
  for (int c = 0; c < 3; ++c) {
    e[c] = response.max_intensity * response.gain[c] * DecodeDrive(drive[c], c, response) *
           std::max(cos_theta, 0.0) / (distance * distance);
  }
  return e;
}

double AutomaticBrightnessScale(std::vector<double> values, double percentile) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !(v > 0); }), values.end());
  if (values.empty()) return 1.0;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(std::floor(percentile / 100.0 * double(values.size() - 1) + 0.5)));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k] > 0 ? 1.0 / values[k] : 1.0;
}

}  // namespace shaderlamps
