// Frame pass: virtual appearance (shading view = the viewer) x radiance adjustment x blend
// weight, as the unscaled linear value v (global scale s = 1); encode.frag applies s and the
// projector's response, or this pass does (ENCODE_OUTPUT) when the lens needs no
// pre-distortion. Built after shading.glsl and response.glsl.
//
// v as shading.glsl's terms regrouped (E_l = I_l e_l, e_l = 1 / d_l^2 for a point light, that
// times its SpotConeFactor for a spot light, 1 for a directional one):
//   v   = w / (I_max gain) * (a * ambient * base + sum_l S_l * I_l * (base / pi + specular * SpecularLobe_l))
//   a   = RadianceAdjustment (0 beyond theta_max),   S_l = a * LightFactor_l * e_l
// a and S (the view-independent factors) depend on the view, theta_max and where the lights
// are, not on the viewer, the weights, the response's range or the lights' intensities: a live
// show keeps them per projector view on the GPU, and a frame whose viewer moved, whose weights
// changed, whose lights dimmed or changed colour, or whose projector's gain or maximum
// intensity changed, only combines them with the surface and the lobes. Where some lights
// moved, a frame shades their S alone (mode 3).
//
// Deferred: gbuffer.frag has drawn the geometry (nearest surface per pixel: unit normal,
// projector-frame depth, material slot, base colour or the coordinates of a texture this pass
// samples); this pass runs once per covered pixel on a full-screen triangle at the far plane,
// the depth test (GL_GREATER against the geometry pass's depth, before the shader) leaving
// out the pixels no surface covers, and where the GL can export a stencil value from a
// shader, the stencil test (before the shader too) the pixels whose surface faces away from
// the projector or lies beyond theta_max (gbuffer.frag's COS_LEVELS). A kept part comes with
// its geometry pass, so a frame of a moving viewer draws no geometry (and samples no
// textures: RESOLVE_SURFACE).
// The point is rebuilt from the depth along the pixel's ray (the point the geometry pass
// interpolated, to float rounding).
//
// One program per variant, the renderer defining (0 or 1 unless said):
//   MAX_LIGHTS (4), NUM_LIGHTS (0..4), LIGHT_POINT_BITS, LIGHT_SHADOW_BITS, LIGHT_CUBE_BITS, LIGHT_SPOT_BITS
//                                                           the renderer's lights, bit i for light i
//                                                           (point: positional, a point or spot light;
//                                                           cube: its shadows from a cube map)
//   BILINEAR_SHADOWS                                        ShadowVisibility's one bilinear tap
//                                                           instead of the tent (ShadowFilter)
//   HAS_SPECULAR                                            some material has specular reflection
//   HAS_WEIGHTS, ENCODE_OUTPUT                              the frame's
//   OUTPUT_BUFFER                                           with ENCODE_OUTPUT: the drive values
//                                                           go to response.glsl's frame_values
//                                                           (Image16's layout), not to output 0
//   TEXTURE_GROUPS (0..8)                                   the deferred texture groups
//                                                           (MaterialTextures) it samples: 0
//                                                           where there are none, or the
//                                                           surface texels are resolved
//   STENCIL_LEAVES_UNLIT                                    the stencil test leaves out the pixels
//                                                           that cannot be lit (gbuffer.frag's
//                                                           COS_LEVELS): no early return where
//                                                           a pixel gives 0
//   RESOLVE_SURFACE                                         mode 1: also write the surface
//                                                           texels resolved, each pixel's base
//                                                           colour in place of its texture
//                                                           coordinates (output 3; a kept
//                                                           part's first frame, so that its
//                                                           later ones sample no textures)
//   PART_MODE  0: shade everything; 1: shade everything and also write a and S (outputs 1, 2);
//              2: read a and S (written by mode 1 or 3 for this projector view), combine them;
//              3: read a and S, shade anew the S of the lights in STALE_LIGHT_BITS (bit i for
//              light i: lights that moved), write a and S, combine them. Each pixel reads its
//              own texel of the textures it writes, once, before writing it (GL 4.5 defines
//              that after glTextureBarrier)
// and response.glsl's RESPONSE_LUT. A CPU driver such as llvmpipe runs both sides of every
// branch under a mask, so what a variant leaves out costs nothing, where a uniform branch
// would cost both sides.
layout(early_fragment_tests) in;

uniform usampler2D gbuffer_surface;  // gbuffer.frag's output, at the frame's resolution
// Texel (slot, 0): specular rgb, shininess; (slot, 1): reflectance, the deferred texture group
// of the slot's base colour (-1: none, or sampled by the geometry pass) and its layer there.
uniform sampler2D material_table;
#if TEXTURE_GROUPS > 0
uniform sampler2DArray deferred_textures[TEXTURE_GROUPS];  // MaterialTextures' deferred groups
#endif
uniform mat3 world_ray_from_fragcoord;  // (x, y, 1) in window pixels -> ray direction at unit projector depth

uniform vec3 viewer_position;
uniform vec3 ambient;

const int kMaxLights = MAX_LIGHTS;  // scene/project.h's kMaxVirtualLights; the code below unrolls 4
uniform vec3 light_position[kMaxLights];
uniform vec3 direction_to_light[kMaxLights];  // a directional light's: unit, against the direction it travels
uniform vec3 light_intensity[kMaxLights];
uniform vec3 spot_axis[kMaxLights];       // a spot light's, unit
uniform float spot_scale[kMaxLights];     // its SpotCone
uniform float spot_offset[kMaxLights];
uniform mat4 light_clip_from_world[kMaxLights];
uniform sampler2DShadow light_shadow_map[kMaxLights];
uniform sampler2DArrayShadow light_cube_shadow_map[kMaxLights];  // a cube map's six faces as layers
uniform float cube_face_tan[kMaxLights];   // a cube map face's tan(half field of view)
uniform vec2 cube_face_depth[kMaxLights];  // its window depth: x + y / (distance along the face's axis)
uniform float shadow_texel[kMaxLights];
uniform float shadow_normal_offset[kMaxLights];  // per unit of clip w (ProjectorRenderer::ShadowNormalOffset)

uniform vec3 projector_centre;
uniform float cos_theta_max;
uniform float inverse_max_intensity;  // 1 / the response's maximum intensity
uniform vec3 inverse_gain;            // 1 / the response's gain
uniform int supersampling;
uniform sampler2D weight_texture;  // the weight image's rows top first (row y at texel row y)
uniform int weight_rows;           // its height
uniform float brightness;  // s, with ENCODE_OUTPUT
uniform sampler2D part_lights_0;  // modes 2, 3: a, S_0, S_1, S_2
uniform sampler2D part_lights_1;  // modes 2, 3: S_3 (r)

layout(location = 0) out vec4 out_linear;
#if PART_MODE == 1 || PART_MODE == 3
layout(location = 1) out vec4 out_part_0;
#if NUM_LIGHTS > 3
layout(location = 2) out vec4 out_part_1;
#endif
#endif
#if RESOLVE_SURFACE
layout(location = 3) out uvec4 out_resolved_surface;  // gbuffer.frag's texel without DEFERRED_TEXTURE
#endif

// The pixel's surface point (world frame) and its material's specular terms, set by ReadSurface.
vec3 surface_point;
vec3 specular;
float shininess;

bool LightIsPoint(int i) { return ((LIGHT_POINT_BITS >> i) & 1) != 0; }
bool LightHasShadow(int i) { return ((LIGHT_SHADOW_BITS >> i) & 1) != 0; }
bool LightHasCubeShadow(int i) { return ((LIGHT_CUBE_BITS >> i) & 1) != 0; }
bool LightIsSpot(int i) { return ((LIGHT_SPOT_BITS >> i) & 1) != 0; }
bool LightIsStale(int i) { return ((STALE_LIGHT_BITS >> i) & 1) != 0; }

// The unit direction from the fragment to light i.
vec3 DirectionToLight(int i) {
  return LightIsPoint(i) ? normalize(light_position[i] - surface_point) : direction_to_light[i];
}

// Light i's irradiance E_l at the fragment (before n.l) is light_intensity[i] times this:
// 1 / d^2 for a point light, that times its cone factor for a spot light, 1 for a directional
// one.
float IrradianceScale(int i) {
  if (!LightIsPoint(i)) return 1.0;
  vec3 to_light = light_position[i] - surface_point;
  float d2 = max(dot(to_light, to_light), 1e-12);
  if (!LightIsSpot(i)) return 1.0 / d2;
  return SpotConeFactor(spot_axis[i], -to_light * inversesqrt(d2), spot_scale[i], spot_offset[i]) / d2;
}

// Light i's cube map at world point p: the face the direction d from the light falls in
// (the one whose axis a has the largest |d_a|), the point's coordinates on it, the face as the
// layer and the point's window depth, as renderer.cc's CubeFaceViewFromWorld and the face's
// projection map them (eye x, y = -sign d_{a+1}, d_{a+2}; clip w = |d_a|).
vec4 CubeShadowCoord(int i, vec3 p) {
  vec3 d = p - light_position[i];
  vec3 a = abs(d);
  vec3 q;  // eye x, eye y, |d_a|
  float face;
  if (a.x >= a.y && a.x >= a.z) {
    q = vec3(d.x >= 0.0 ? -d.y : d.y, d.z, a.x);
    face = d.x >= 0.0 ? 0.0 : 1.0;
  } else if (a.y >= a.z) {
    q = vec3(d.y >= 0.0 ? -d.z : d.z, d.x, a.y);
    face = d.y >= 0.0 ? 2.0 : 3.0;
  } else {
    q = vec3(d.z >= 0.0 ? -d.x : d.x, d.y, a.z);
    face = d.z >= 0.0 ? 4.0 : 5.0;
  }
  return vec4(0.5 + 0.5 * q.xy / (cube_face_tan[i] * q.z), face, cube_face_depth[i].x + cube_face_depth[i].y / q.z);
}

// Percentage-closer filtering: 2 x 2 hardware-bilinear comparison taps half a texel apart,
// a tent filter over 3 x 3 texels (soft, filtered shadow edges at a quarter of the lookups
// of a 3 x 3 tap kernel): lit to shadowed over 2 texels across an edge along the map's rows
// or columns, 2 sqrt 2 across a diagonal one. With BILINEAR_SHADOWS one such tap at the
// point: over 1 texel (sqrt 2 across a diagonal edge), at a quarter of the lookups.
// Normal-offset lookup: the point is moved along the normal by a few texels so that a sloped
// surface does not shadow itself between the taps (acne). A cube map's taps stay on the
// point's face: its guard band holds what they reach past the face's 90 degrees.
float ShadowVisibility(int i, vec3 point, vec3 normal) {
  if (!LightHasShadow(i)) return 1.0;
  float h = 0.5 * shadow_texel[i];
  // The offset is 3 texels where the point is: in proportion to its clip w (1 everywhere for
  // a directional light; a point light's texels grow with the depth along its view).
  if (LightHasCubeShadow(i)) {
    vec3 a = abs(point - light_position[i]);
    vec4 c = CubeShadowCoord(i, point + shadow_normal_offset[i] * max(a.x, max(a.y, a.z)) * normal);
#if BILINEAR_SHADOWS
    return texture(light_cube_shadow_map[i], c);
#else
    return 0.25 * (texture(light_cube_shadow_map[i], vec4(c.xy + vec2(-h, -h), c.zw)) +
                   texture(light_cube_shadow_map[i], vec4(c.xy + vec2(h, -h), c.zw)) +
                   texture(light_cube_shadow_map[i], vec4(c.xy + vec2(-h, h), c.zw)) +
                   texture(light_cube_shadow_map[i], vec4(c.xy + vec2(h, h), c.zw)));
#endif
  }
  mat4 clip_from_world = light_clip_from_world[i];
  vec3 ndc;
  if (LightIsPoint(i)) {
    vec4 w_row = vec4(clip_from_world[0][3], clip_from_world[1][3], clip_from_world[2][3], clip_from_world[3][3]);
    vec4 clip = clip_from_world * vec4(point + (shadow_normal_offset[i] * dot(w_row, vec4(point, 1.0))) * normal, 1.0);
    ndc = clip.xyz / clip.w;
  } else {
    // An orthographic view: clip w is 1.
    ndc = (clip_from_world * vec4(point + shadow_normal_offset[i] * normal, 1.0)).xyz;
  }
  vec3 coord = ndc * 0.5 + 0.5;
  if (any(lessThan(coord, vec3(0.0))) || any(greaterThan(coord, vec3(1.0)))) return 1.0;
#if BILINEAR_SHADOWS
  return texture(light_shadow_map[i], coord);
#else
  return 0.25 * (texture(light_shadow_map[i], vec3(coord.xy + vec2(-h, -h), coord.z)) +
                 texture(light_shadow_map[i], vec3(coord.xy + vec2(h, -h), coord.z)) +
                 texture(light_shadow_map[i], vec3(coord.xy + vec2(-h, h), coord.z)) +
                 texture(light_shadow_map[i], vec3(coord.xy + vec2(h, h), coord.z)));
#endif
}

// Light i's term of v's sum for its view-independent factor S_i: what the surface reflects of
// it toward the viewer, diffuse and specular.
vec3 LightTerm(int i, float s_i, vec3 n, vec3 base, vec3 to_viewer) {
  vec3 reflected = base / kPi;
#if HAS_SPECULAR
  reflected += specular * SpecularLobe(n, to_viewer, DirectionToLight(i), shininess);
#endif
  return (s_i * light_intensity[i]) * reflected;
}

// v from the view-independent factors a and S at the surface read by ReadSurface. Each light
// is called with a constant index and the calls past NUM_LIGHTS are constant-false, so every
// light keeps only its own code (a loop, even of constant length, was measured slower on
// llvmpipe).
vec3 Value(float weight, float a, float s[kMaxLights], vec3 n, vec3 base) {
#if HAS_SPECULAR
  vec3 to_viewer = normalize(viewer_position - surface_point);
#else
  vec3 to_viewer = vec3(0.0);
#endif
  vec3 sum = a * ambient * base;
  if (NUM_LIGHTS > 0) sum += LightTerm(0, s[0], n, base, to_viewer);
  if (NUM_LIGHTS > 1) sum += LightTerm(1, s[1], n, base, to_viewer);
  if (NUM_LIGHTS > 2) sum += LightTerm(2, s[2], n, base, to_viewer);
  if (NUM_LIGHTS > 3) sum += LightTerm(3, s[3], n, base, to_viewer);
  return (weight * inverse_max_intensity) * sum * inverse_gain;
}

// Light i's view-independent factor S_i = a * LightFactor_i * e_i.
float LightScale(int i, vec3 n, float a) {
  return a * LightFactor(n, DirectionToLight(i), ShadowVisibility(i, surface_point, n)) * IrradianceScale(i);
}

// The pixel's blend weight (1 without weights).
float Weight() {
#if HAS_WEIGHTS
  // The weight texel under the pixel's centre (x + 0.5) / k, in rows top first (the GL window
  // origin is the bottom row). A kept part is never supersampled; the float divide stays
  // vectorised on a CPU driver, where an integer one runs lane by lane.
#if PART_MODE == 0
  ivec2 pixel = ivec2(gl_FragCoord.xy / float(supersampling));
#else
  ivec2 pixel = ivec2(gl_FragCoord.xy);
#endif
  pixel.y = weight_rows - 1 - pixel.y;
  return texelFetch(weight_texture, pixel, 0).r;
#else
  return 1.0;
#endif
}

void Output(vec3 v) {
#if OUTPUT_BUFFER
  // The buffer is cleared to 0: a pixel no invocation stores is black, as in an output cleared to 0.
  StoreDrive(gl_FragCoord.xy, EncodeScaled(v, brightness));
#elif ENCODE_OUTPUT
  out_linear = EncodeScaled(v, brightness);
#else
  out_linear = vec4(v, 1.0);
#endif
}

// Output(vec3(0.0)), a drive of 0 (Encode(0) is 0): which a buffer cleared to 0 already holds.
void OutputZero() {
#if !OUTPUT_BUFFER
  Output(vec3(0.0));
#endif
}

#if TEXTURE_GROUPS > 0
// Deferred texture group g's array at (u, v, layer), rgb (one branch per group: the index of
// a sampler array must be the same for every invocation).
vec3 SampleDeferredTexture(int g, vec3 coord) {
  vec3 texel = vec3(1.0);
  if (g == 0) texel = textureLod(deferred_textures[0], coord, 0.0).rgb;
#if TEXTURE_GROUPS > 1
  else if (g == 1) texel = textureLod(deferred_textures[1], coord, 0.0).rgb;
#endif
#if TEXTURE_GROUPS > 2
  else if (g == 2) texel = textureLod(deferred_textures[2], coord, 0.0).rgb;
#endif
#if TEXTURE_GROUPS > 3
  else if (g == 3) texel = textureLod(deferred_textures[3], coord, 0.0).rgb;
#endif
#if TEXTURE_GROUPS > 4
  else if (g == 4) texel = textureLod(deferred_textures[4], coord, 0.0).rgb;
#endif
#if TEXTURE_GROUPS > 5
  else if (g == 5) texel = textureLod(deferred_textures[5], coord, 0.0).rgb;
#endif
#if TEXTURE_GROUPS > 6
  else if (g == 6) texel = textureLod(deferred_textures[6], coord, 0.0).rgb;
#endif
#if TEXTURE_GROUPS > 7
  else if (g == 7) texel = textureLod(deferred_textures[7], coord, 0.0).rgb;
#endif
  return texel;
}
#endif

// Reads the geometry pass's outputs at this pixel: sets surface_point, specular and shininess,
// returns the unit normal, the base colour (for a deferred texture, sampled here: its layer
// holds the albedo times the texture), the material slot (-1 for a back face) and the slot's
// reflectance.
void ReadSurface(out vec3 n, out vec3 base, out int slot, out float reflectance) {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  uvec4 surface = texelFetch(gbuffer_surface, pixel, 0);
  vec2 p = unpackSnorm2x16(surface.x);
  n = vec3(p, 1.0 - abs(p.x) - abs(p.y));  // gbuffer.frag's octahedral map, inverted
  if (n.z < 0.0) n.xy = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
  n = normalize(n);
  slot = int(surface.w >> 16) - 1;
  surface_point = projector_centre + world_ray_from_fragcoord * (vec3(gl_FragCoord.xy, 1.0) * uintBitsToFloat(surface.y));
  int column = max(slot, 0);
  vec4 material = texelFetch(material_table, ivec2(column, 0), 0);
  specular = material.rgb;
  shininess = material.a;
  vec3 surface_material = texelFetch(material_table, ivec2(column, 1), 0).rgb;  // reflectance, group, layer
  reflectance = surface_material.r;
  // The base colour as half floats (z, and w's low 16 bits), sampled here for a deferred
  // texture: rounded alike, a resolved texel gives the colour this frame uses.
  uvec2 colour = surface.zw;
#if TEXTURE_GROUPS > 0
  if (surface_material.g >= 0.0) {
    vec2 uv = vec2(float(surface.z & 0xffffffu), float(((surface.z >> 24) << 16) | (surface.w & 0xffffu))) * (1.0 / 16777216.0);
    vec3 sampled = SampleDeferredTexture(int(surface_material.g), vec3(uv, surface_material.b));
    colour = uvec2(packHalf2x16(sampled.rg), (packHalf2x16(vec2(sampled.b, 0.0)) & 0xffffu) | (surface.w & 0xffff0000u));
  }
#endif
  base = vec3(unpackHalf2x16(colour.x), unpackHalf2x16(colour.y & 0xffffu).x);
#if RESOLVE_SURFACE
  out_resolved_surface = uvec4(surface.xy, colour);
#endif
}

void WriteParts(float a, float s[kMaxLights]) {
#if PART_MODE == 1 || PART_MODE == 3
  out_part_0 = vec4(a, s[0], s[1], s[2]);
#if NUM_LIGHTS > 3
  out_part_1 = vec4(s[3], 0.0, 0.0, 0.0);
#endif
#endif
}

// The kept part's a (returned) and S at this pixel.
float ReadPart(out float s[kMaxLights]) {
  vec4 part_0 = texelFetch(part_lights_0, ivec2(gl_FragCoord.xy), 0);
  float s_3 = NUM_LIGHTS > 3 ? texelFetch(part_lights_1, ivec2(gl_FragCoord.xy), 0).r : 0.0;
  s = float[](part_0.g, part_0.b, part_0.a, s_3);
  return part_0.r;
}

#if PART_MODE == 2

void main() {
  float s[kMaxLights];
  float a = ReadPart(s);
  vec3 n, base;
  int slot;
  float reflectance;
  ReadSurface(n, base, slot, reflectance);
  Output(Value(Weight(), a, s, n, base));
}

#elif PART_MODE == 3

void main() {
  float s[kMaxLights];
  float a = ReadPart(s);
  vec3 n, base;
  int slot;
  float reflectance;
  ReadSurface(n, base, slot, reflectance);
  if (a <= 0.0) {  // a back face, or theta_p beyond theta_max: every S is 0, as mode 1 wrote it
    WriteParts(a, s);
    OutputZero();
    return;
  }
  if (NUM_LIGHTS > 0 && LightIsStale(0)) s[0] = LightScale(0, n, a);
  if (NUM_LIGHTS > 1 && LightIsStale(1)) s[1] = LightScale(1, n, a);
  if (NUM_LIGHTS > 2 && LightIsStale(2)) s[2] = LightScale(2, n, a);
  if (NUM_LIGHTS > 3 && LightIsStale(3)) s[3] = LightScale(3, n, a);
  WriteParts(a, s);
  Output(Value(Weight(), a, s, n, base));
}

#else

void main() {
  float s[kMaxLights] = float[](0.0, 0.0, 0.0, 0.0);
  // What gives 0: a back face, theta_p beyond theta_max and, where no part is kept (which must
  // hold for any weights), blend weight 0 (another projector lights the point).
  vec3 n, base;
  int slot;
  float reflectance;
  ReadSurface(n, base, slot, reflectance);
  float weight = Weight();
  float a = RadianceAdjustment(surface_point, n, projector_centre, reflectance, cos_theta_max);
  bool shaded = slot >= 0 && a > 0.0 && (PART_MODE == 1 || weight > 0.0);
#if !STENCIL_LEAVES_UNLIT
  // A GPU skips the rest where a whole group of pixels returns here.
  if (!shaded) {
    WriteParts(0.0, s);
    OutputZero();
    return;
  }
#endif
  // Where the stencil test has left out the unlit pixels, no early return: a CPU driver runs
  // the rest under a mask anyway, and the mask's bookkeeping cost more (measured on llvmpipe).
  // a = 0 makes every S 0, as the return would have written them.
  a = shaded ? a : 0.0;
  if (NUM_LIGHTS > 0) s[0] = LightScale(0, n, a);
  if (NUM_LIGHTS > 1) s[1] = LightScale(1, n, a);
  if (NUM_LIGHTS > 2) s[2] = LightScale(2, n, a);
  if (NUM_LIGHTS > 3) s[3] = LightScale(3, n, a);
  WriteParts(a, s);
  vec3 v = Value(weight, a, s, n, base);
  Output(shaded ? v : vec3(0.0));
}

#endif
