#version 450 core
// GLSL mirror of shading/shading.h: the same formulas, as the terms frame.frag groups. A GL
// test compares the frame with the CPU reference at the coverage pass's points.
const float kPi = 3.14159265358979323846;

float CosTheta(vec3 point, vec3 normal, vec3 projector_centre) {
  return dot(normal, normalize(projector_centre - point));
}

// shading/ShadeVirtual, per light l: E_l * LightFactor * (albedo / pi + specular * SpecularLobe);
// shading/RequiredIntensity: L * RadianceAdjustment. frame.frag groups the terms so that the
// view-independent ones can be kept between frames.

// The specular lobe without its colour: (s + 8) / (8 pi) * max(0, n.h)^s.
float SpecularLobe(vec3 normal, vec3 to_viewer, vec3 direction_to_light, float shininess) {
  vec3 h = normalize(direction_to_light + to_viewer);
  float n_dot_h = max(0.0, dot(normal, h));
  return (shininess + 8.0) / (8.0 * kPi) * pow(n_dot_h, shininess);
}

// visibility * max(0, n.l), 0 where either is 0.
float LightFactor(vec3 normal, vec3 direction_to_light, float visibility) {
  float n_dot_l = dot(normal, direction_to_light);
  return n_dot_l <= 0.0 || visibility <= 0.0 ? 0.0 : visibility * n_dot_l;
}

// A spot light's fall-off about its axis, shading/SpotConeFactor: clamp(cos * scale + offset,
// 0, 1)^2 for the cosine between the axis and the direction from the light.
float SpotConeFactor(vec3 axis, vec3 direction_from_light, float scale, float offset) {
  float t = clamp(dot(axis, direction_from_light) * scale + offset, 0.0, 1.0);
  return t * t;
}

// pi d^2 / (k_u cos theta), 0 beyond theta_max.
float RadianceAdjustment(vec3 point, vec3 normal, vec3 projector_centre, float reflectance, float cos_theta_max) {
  float cos_theta = CosTheta(point, normal, projector_centre);
  if (cos_theta < cos_theta_max || cos_theta <= 0.0) return 0.0;
  vec3 d = projector_centre - point;
  return kPi * dot(d, d) / (reflectance * cos_theta);
}
