#version 450 core
// Encoding pass: global brightness s, then the projector's response (gamma or LUT, black
// level) from linear value to drive value, as shading/EncodeDrive. With lens distortion, each
// physical pixel reads the rendered (ideal pinhole) frame where its ray lands (remap).
in vec2 v_uv;

uniform sampler2D linear_frame;
uniform float brightness;
uniform float gamma;
uniform float black_level;
uniform int lut_size;  // 0: gamma
uniform sampler2D lut;  // lut_size x 1, RGB emitted fractions at drive i / (lut_size - 1)
uniform bool has_remap;
uniform sampler2D remap;  // RG: source pixel position (pixels, GL origin) per output pixel

layout(location = 0) out vec4 out_drive;

float Encode(float v, int c) {
  float r = clamp((v - black_level) / (1.0 - black_level), 0.0, 1.0);
  if (lut_size == 0) return pow(r, 1.0 / gamma);
  float first = texelFetch(lut, ivec2(0, 0), 0)[c];
  float last = texelFetch(lut, ivec2(lut_size - 1, 0), 0)[c];
  if (r <= first) return 0.0;
  if (r >= last) return 1.0;
  int hi = 1;
  while (hi < lut_size - 1 && texelFetch(lut, ivec2(hi, 0), 0)[c] < r) ++hi;
  float r0 = texelFetch(lut, ivec2(hi - 1, 0), 0)[c];
  float r1 = texelFetch(lut, ivec2(hi, 0), 0)[c];
  float t = r1 > r0 ? (r - r0) / (r1 - r0) : 0.0;
  return (float(hi - 1) + t) / float(lut_size - 1);
}

void main() {
  vec3 v;
  if (has_remap) {
    vec2 source = texelFetch(remap, ivec2(gl_FragCoord.xy), 0).rg;
    v = texture(linear_frame, source / vec2(textureSize(linear_frame, 0))).rgb;
  } else {
    v = texelFetch(linear_frame, ivec2(gl_FragCoord.xy), 0).rgb;
  }
  v *= brightness;
  out_drive = vec4(Encode(v.r, 0), Encode(v.g, 1), Encode(v.b, 2), 1.0);
}
