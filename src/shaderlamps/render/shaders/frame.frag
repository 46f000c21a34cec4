// Frame pass: virtual appearance (shading view = the viewer) x radiance adjustment x blend
// weight, as the unscaled linear value v (global scale s = 1); encode.frag applies s and the
// projector's response, or this pass does (encode_output) when the lens needs no
// pre-distortion. Built after shading.glsl and response.glsl.
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;

uniform vec3 albedo;
uniform bool has_texture;
uniform sampler2D albedo_texture;
uniform vec3 specular;
uniform float shininess;
uniform float reflectance;
uniform vec3 viewer_position;
uniform vec3 ambient;

const int kMaxLights = 4;
uniform int num_lights;
uniform int light_is_point[kMaxLights];
uniform vec3 light_position[kMaxLights];
uniform vec3 light_direction[kMaxLights];
uniform vec3 light_intensity[kMaxLights];
uniform int light_has_shadow[kMaxLights];
uniform mat4 light_clip_from_world[kMaxLights];
uniform sampler2DShadow light_shadow_map[kMaxLights];
uniform float shadow_texel[kMaxLights];
uniform float shadow_normal_offset[kMaxLights];  // world units, about 1.5 shadow texels

uniform vec3 projector_centre;
uniform float cos_theta_max;
uniform float max_intensity;
uniform vec3 gain;
uniform bool has_weights;
uniform int supersampling;
uniform sampler2D weight_texture;
uniform bool encode_output;  // write drive values Encode(s v) instead of v
uniform float brightness;    // s, when encode_output

layout(location = 0) out vec4 out_linear;

// Percentage-closer filtering: 2 x 2 hardware-bilinear comparison taps half a texel apart,
// a tent filter over 3 x 3 texels (soft, filtered shadow edges at a quarter of the lookups
// of a 3 x 3 tap kernel). Normal-offset lookup: the point is moved along the normal by a
// few texels so that a sloped surface does not shadow itself between the taps (acne).
float ShadowVisibility(int i, vec3 point, vec3 normal) {
  if (light_has_shadow[i] == 0) return 1.0;
  vec4 clip = light_clip_from_world[i] * vec4(point + shadow_normal_offset[i] * normal, 1.0);
  vec3 ndc = clip.xyz / clip.w;
  vec3 coord = ndc * 0.5 + 0.5;
  if (any(lessThan(coord, vec3(0.0))) || any(greaterThan(coord, vec3(1.0)))) return 1.0;
  float h = 0.5 * shadow_texel[i];
  return 0.25 * (texture(light_shadow_map[i], vec3(coord.xy + vec2(-h, -h), coord.z)) +
                 texture(light_shadow_map[i], vec3(coord.xy + vec2(h, -h), coord.z)) +
                 texture(light_shadow_map[i], vec3(coord.xy + vec2(-h, h), coord.z)) +
                 texture(light_shadow_map[i], vec3(coord.xy + vec2(h, h), coord.z)));
}

void main() {
  // Early outs first, cheapest first (a CPU driver shades every fragment): back faces,
  // blend weight 0 (another projector lights the point) and theta_p beyond theta_max give 0.
  if (!gl_FrontFacing) {
    out_linear = vec4(0.0);
    return;
  }
  float weight = has_weights ? texelFetch(weight_texture, ivec2(gl_FragCoord.xy) / supersampling, 0).r : 1.0;
  vec3 n = normalize(v_normal);
  if (weight <= 0.0 || CosTheta(v_position, n, projector_centre) < cos_theta_max) {
    out_linear = vec4(0.0);
    return;
  }
  vec3 base = albedo;
  if (has_texture) base *= texture(albedo_texture, v_uv).rgb;
  vec3 to_viewer = normalize(viewer_position - v_position);
  vec3 radiance = ambient * base;
  for (int i = 0; i < num_lights; ++i) {
    vec3 direction;
    vec3 irradiance;
    if (light_is_point[i] != 0) {
      vec3 to_light = light_position[i] - v_position;
      float d2 = max(dot(to_light, to_light), 1e-12);
      direction = to_light / sqrt(d2);
      irradiance = light_intensity[i] / d2;
    } else {
      direction = -normalize(light_direction[i]);
      irradiance = light_intensity[i];
    }
    // A surface facing away from the light gets nothing from it: no shadow lookup needed.
    if (dot(n, direction) <= 0.0) continue;
    radiance += ShadeLight(v_position, n, to_viewer, base, specular, shininess, direction, irradiance,
                           ShadowVisibility(i, v_position, n));
  }
  vec3 intensity = RequiredIntensity(radiance, v_position, n, projector_centre, reflectance, cos_theta_max);
  vec3 v = weight / max_intensity * intensity / gain;
  if (encode_output) {
    out_linear = EncodeScaled(v, brightness);
  } else {
    out_linear = vec4(v, 1.0);
  }
}
