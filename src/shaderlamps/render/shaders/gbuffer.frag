#version 450 core
// Geometry pass of the frame (deferred shading): per pixel the nearest surface's unit normal,
// its depth in the projector frame, its base colour (the material group's albedo times its
// texture) and its material slot, packed into one RGBA32UI texel (16 bytes, as the bare
// render's RGBA32F colour); frame.frag then shades each pixel once from these. The program
// defines HAS_TEXTURE (0 or 1), the material group's.
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;

uniform vec3 albedo;
uniform sampler2D albedo_texture;
uniform uint slot;       // the group's column of the material table
uniform vec4 depth_row;  // row 2 of proj_from_world: z in the projector frame

// x: the normal, octahedral, two 16-bit snorms; y: the depth (float bits); z: base r, g
// (half floats); w: base b (half float, low 16 bits), slot + 1 (high 16 bits; 0 for a back
// face). Read by frame.frag's ReadSurface.
layout(location = 0) out uvec4 out_surface;

// The octahedral map of a direction to [-1, 1]^2 (n need not be unit: the map divides by its
// L1 norm, so the interpolated vertex normal goes in as it is).
vec2 OctahedralFromDirection(vec3 n) {
  n /= abs(n.x) + abs(n.y) + abs(n.z);
  vec2 p = n.xy;
  if (n.z < 0.0) p = (1.0 - abs(p.yx)) * vec2(p.x >= 0.0 ? 1.0 : -1.0, p.y >= 0.0 ? 1.0 : -1.0);
  return p;
}

void main() {
  vec3 base = albedo;
#if HAS_TEXTURE
  base *= texture(albedo_texture, v_uv).rgb;
#endif
  out_surface = uvec4(packSnorm2x16(OctahedralFromDirection(v_normal)),
                      floatBitsToUint(dot(depth_row, vec4(v_position, 1.0))), packHalf2x16(base.rg),
                      (packHalf2x16(vec2(base.b, 0.0)) & 0xffffu) | ((gl_FrontFacing ? slot + 1u : 0u) << 16));
}
