#version 450 core
// The bare textured render: albedo only (the baseline the benchmark compares against).
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;
uniform vec3 albedo;
uniform bool has_texture;
uniform sampler2D albedo_texture;
layout(location = 0) out vec4 out_color;
void main() {
  vec3 base = albedo;
  if (has_texture) base *= texture(albedo_texture, v_uv).rgb;
  out_color = vec4(base, 1.0);
}
