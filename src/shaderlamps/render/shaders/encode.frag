// Encoding pass: global brightness s, then the projector's response (response.glsl). With
// lens distortion, each physical pixel reads the rendered (ideal pinhole) frame where its ray
// lands (remap). Built after shading.glsl (#version) and response.glsl.
in vec2 v_uv;

uniform sampler2D linear_frame;
uniform float brightness;
uniform bool has_remap;
uniform sampler2D remap;  // RG: source pixel position (pixels, GL origin) per output pixel

layout(location = 0) out vec4 out_drive;

void main() {
  vec3 v;
  if (has_remap) {
    vec2 source = texelFetch(remap, ivec2(gl_FragCoord.xy), 0).rg;
    v = texture(linear_frame, source / vec2(textureSize(linear_frame, 0))).rgb;
  } else {
    v = texelFetch(linear_frame, ivec2(gl_FragCoord.xy), 0).rgb;
  }
  out_drive = EncodeScaled(v, brightness);
}
