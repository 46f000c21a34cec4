// Encoding pass: global brightness s, then the projector's response (response.glsl). With
// lens distortion, each physical pixel reads the rendered (ideal pinhole) frame where its ray
// lands (remap; the program defines HAS_REMAP 0 or 1). Every pixel is written: as output 0,
// or with response.glsl's OUTPUT_BUFFER into frame_values. Built after shading.glsl
// (#version) and response.glsl.
in vec2 v_uv;

uniform sampler2D linear_frame;
uniform float brightness;
uniform sampler2D remap;  // RG: source pixel position (pixels, GL origin) per output pixel

layout(location = 0) out vec4 out_drive;

void main() {
#if HAS_REMAP
  vec2 source = texelFetch(remap, ivec2(gl_FragCoord.xy), 0).rg;
  vec3 v = texture(linear_frame, source / vec2(textureSize(linear_frame, 0))).rgb;
#else
  vec3 v = texelFetch(linear_frame, ivec2(gl_FragCoord.xy), 0).rgb;
#endif
#if OUTPUT_BUFFER
  StoreDrive(gl_FragCoord.xy, EncodeScaled(v, brightness));
#else
  out_drive = EncodeScaled(v, brightness);
#endif
}
