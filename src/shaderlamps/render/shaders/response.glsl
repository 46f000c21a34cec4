// The projector's response, as shading/EncodeDrive: linear value (after the global
// brightness s) to drive value, through a gamma or a per-channel LUT, black level aware.
// Used by the encoding pass and by the frame pass when it encodes in the same pass. The
// program defines RESPONSE_LUT: 1 for a per-channel LUT, 0 for a gamma curve, and
// OUTPUT_BUFFER: 1 where the pass stores its drive values in frame_values (StoreDrive), 0
// where it writes them as output 0.
uniform float black_level;
uniform float inverse_black_range;  // 1 / (1 - black_level)
#if RESPONSE_LUT
uniform int lut_size;
uniform sampler2D lut;  // lut_size x 1, RGB emitted fractions at drive i / (lut_size - 1)
#else
uniform float inverse_gamma;  // 1 / gamma
#endif

float Encode(float v, int c) {
  float r = clamp((v - black_level) * inverse_black_range, 0.0, 1.0);
#if !RESPONSE_LUT
  return pow(r, inverse_gamma);
#else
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
#endif
}

// The drive values of linear value v at global brightness s, as a colour output.
vec4 EncodeScaled(vec3 v, float s) {
  v *= s;
  return vec4(Encode(v.r, 0), Encode(v.g, 1), Encode(v.b, 2), 1.0);
}

#if OUTPUT_BUFFER
// The frame's drive values in Image16's layout: r, g, b of pixel (x, row y counted from the
// top) at 3 (y width + x), 16-bit unsigned normalised as an RGBA16 output would hold them
// (RendererOptions::write_frames_to_buffer).
layout(r16, binding = 0) uniform writeonly imageBuffer frame_values;
uniform ivec2 frame_size;  // its width and height in pixels

// Stores the drive values of the pixel at window position `fragcoord` (GL's origin, the bottom row).
void StoreDrive(vec2 fragcoord, vec4 drive) {
  int first = 3 * ((frame_size.y - 1 - int(fragcoord.y)) * frame_size.x + int(fragcoord.x));
  imageStore(frame_values, first, drive.rrrr);
  imageStore(frame_values, first + 1, drive.gggg);
  imageStore(frame_values, first + 2, drive.bbbb);
}
#endif
