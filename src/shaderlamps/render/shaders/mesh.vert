#version 450 core
// Mesh vertices are in the world frame; one transform to clip space. A fragment stage reads
// the outputs it needs (the linker drops the others): the world position, the depth along
// `depth_row` (the geometry pass's: row 2 of proj_from_world, z in the projector frame, which
// the rasteriser interpolates as it would the position), the normal, the texture
// coordinates and the vector to `projector_centre` (for the geometry pass's stencil levels:
// interpolated, it makes that pass faster on llvmpipe than the position subtracted per
// fragment did).
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;

uniform mat4 clip_from_world;
uniform vec4 depth_row;
uniform vec3 projector_centre;

out vec3 v_position;
out float v_depth;
out vec3 v_normal;
out vec2 v_uv;
out vec3 v_to_projector;

void main() {
  v_position = position;
  v_depth = dot(depth_row, vec4(position, 1.0));
  v_normal = normal;
  v_uv = uv;
  v_to_projector = projector_centre - position;
  gl_Position = clip_from_world * vec4(position, 1.0);
}
