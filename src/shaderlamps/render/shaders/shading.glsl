#version 450 core
// GLSL mirror of shading/shading.h: the same formulas, line by line. A GL test compares the
// two at the coverage pass's points.
const float kPi = 3.14159265358979323846;

float CosTheta(vec3 point, vec3 normal, vec3 projector_centre) {
  return dot(normal, normalize(projector_centre - point));
}

// ShadeVirtual for one light: visibility * E_l * max(0, n.l) * (albedo / pi + specular * (s + 8) / (8 pi) * max(0, n.h)^s)
vec3 ShadeLight(vec3 point, vec3 normal, vec3 to_viewer, vec3 albedo, vec3 specular, float shininess,
                vec3 direction_to_light, vec3 irradiance, float visibility) {
  float n_dot_l = dot(normal, direction_to_light);
  if (n_dot_l <= 0.0 || visibility <= 0.0) return vec3(0.0);
  vec3 h = normalize(direction_to_light + to_viewer);
  float n_dot_h = max(0.0, dot(normal, h));
  vec3 brdf = albedo / kPi + specular * ((shininess + 8.0) / (8.0 * kPi) * pow(n_dot_h, shininess));
  return visibility * n_dot_l * brdf * irradiance;
}

// RequiredIntensity: L * pi * d^2 / (k_u * cos theta), 0 beyond theta_max.
vec3 RequiredIntensity(vec3 radiance, vec3 point, vec3 normal, vec3 projector_centre, float reflectance,
                       float cos_theta_max) {
  float cos_theta = CosTheta(point, normal, projector_centre);
  if (cos_theta < cos_theta_max || cos_theta <= 0.0) return vec3(0.0);
  vec3 d = projector_centre - point;
  return radiance * (kPi * dot(d, d) / (reflectance * cos_theta));
}
