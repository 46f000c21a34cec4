#version 450 core
// Geometry pass of the frame (deferred shading): per pixel the nearest surface's unit normal,
// its depth in the projector frame, its material slot and either its base colour (the
// material group's albedo times its texture, sampled here) or, for a texture the shading pass
// samples (deferred texturing: once per covered pixel instead of at each of the fragments
// this pass draws there), its texture coordinates; packed into one RGBA32UI texel (16 bytes,
// as the bare render's RGBA32F colour). frame.frag then shades each pixel once from these.
// The program defines HAS_TEXTURE (0 or 1: the group's texture sampled here),
// DEFERRED_TEXTURE (0 or 1: the group's texture coordinates stored) and COS_LEVELS (0, or the
// levels per unit of cos theta_p of the stencil value written, below).
#if COS_LEVELS > 0
#extension GL_ARB_shader_stencil_export : require
in vec3 v_to_projector;  // mesh.vert's: the projector's centre minus the position
#endif
in float v_depth;  // mesh.vert's: z in the projector frame
in vec3 v_normal;
in vec2 v_uv;

uniform vec3 albedo;
uniform sampler2D albedo_texture;
uniform uint slot;  // the group's column of the material table

// x: the normal, octahedral, two 16-bit snorms; y: the depth (float bits); w's high 16 bits:
// slot + 1 (0 for a back face). Without DEFERRED_TEXTURE z: base r, g (half floats), w's low
// 16 bits: base b (half float); with it the texture coordinates' fractional parts (the
// textures repeat), 24 bits each: u in z's low 24 bits, v's high 8 bits in z's high 8, its
// low 16 in w's low 16. Read by frame.frag's ReadSurface.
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
#if DEFERRED_TEXTURE
  // 24-bit fixed point, truncated (fract rounds to 1.0 for a coordinate just below an integer).
  uvec2 uv = min(uvec2(fract(v_uv) * 16777216.0), uvec2(0xffffffu));
  uvec2 zw = uvec2(uv.x | ((uv.y >> 16) << 24), uv.y & 0xffffu);
#else
  vec3 base = albedo;
#if HAS_TEXTURE
  base *= texture(albedo_texture, v_uv).rgb;
#endif
  uvec2 zw = uvec2(packHalf2x16(base.rg), packHalf2x16(vec2(base.b, 0.0)) & 0xffffu);
#endif
#if COS_LEVELS > 0
  // The stencil value, so that frame.frag's stencil test leaves out the pixels it would give 0
  // as unlit (a CPU driver runs a shader over whole 4 x 4 blocks under a mask, a test before
  // the shader skips the blocks it leaves empty): 0 for a back face, else the level of
  // cos theta_p here, floor(COS_LEVELS cos) + 2 within [1, 255], 255 where the cosine is not
  // a number. The shading pass rebuilds the point from the depth and decodes the normal
  // stored at 16 bits a coordinate, so its cosine differs from this one by far less than
  // 1 / COS_LEVELS; a pixel it finds lit (cos >= cos theta_max) has a level of at least
  // floor(COS_LEVELS cos theta_max) + 1, the reference the renderer tests against
  // (renderer.cc's StencilReferenceOf).
  float cos_theta = dot(v_normal, v_to_projector) * inversesqrt(dot(v_normal, v_normal) * dot(v_to_projector, v_to_projector));
  int level = isnan(cos_theta) ? 255 : clamp(int(floor(cos_theta * float(COS_LEVELS))) + 2, 1, 255);
  gl_FragStencilRefARB = gl_FrontFacing ? level : 0;
#endif
  out_surface = uvec4(packSnorm2x16(OctahedralFromDirection(v_normal)), floatBitsToUint(v_depth), zw.x,
                      zw.y | ((gl_FrontFacing ? slot + 1u : 0u) << 16));
}
