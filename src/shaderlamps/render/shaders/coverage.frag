// Coverage pass: per projector pixel the surface point, physical normal, depth, ids and the
// lit flag (front-facing and theta_p <= theta_max), as blending/coverage.h defines them.
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;

uniform vec3 projector_centre;
uniform vec4 depth_row;  // row 2 of proj_from_world: z in the projector frame
uniform float cos_theta_max;
uniform int object_id;
uniform int material_id;
uniform int triangle_base;

layout(location = 0) out vec4 out_point;   // xyz world, w depth
layout(location = 1) out vec4 out_normal;  // xyz normal, w cos theta
layout(location = 2) out ivec4 out_ids;    // object, triangle, material, lit
layout(location = 3) out vec4 out_uv;

void main() {
  vec3 n = normalize(v_normal);
  float cos_theta = CosTheta(v_position, n, projector_centre);
  bool lit = gl_FrontFacing && cos_theta >= cos_theta_max;
  out_point = vec4(v_position, dot(depth_row, vec4(v_position, 1.0)));
  out_normal = vec4(n, cos_theta);
  out_ids = ivec4(object_id, triangle_base + gl_PrimitiveID, material_id, lit ? 1 : 0);
  out_uv = vec4(v_uv, 0.0, 0.0);
}
