#version 450 core
// The bare textured render: albedo only (the baseline the benchmark compares against). The
// program defines HAS_TEXTURE (0 or 1), the material group's.
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;
uniform vec3 albedo;
uniform sampler2D albedo_texture;
layout(location = 0) out vec4 out_color;
void main() {
  vec3 base = albedo;
#if HAS_TEXTURE
  base *= texture(albedo_texture, v_uv).rgb;
#endif
  out_color = vec4(base, 1.0);
}
