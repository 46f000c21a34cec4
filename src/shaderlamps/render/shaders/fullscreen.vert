#version 450 core
// One triangle covering the viewport; uv = (0,0) bottom-left, (1,1) top-right. With
// AT_FAR_PLANE defined to 1 the triangle lies on the far plane (window depth 1), so that a
// depth test GL_GREATER against a geometry pass's depth keeps the pixels a surface covers.
out vec2 v_uv;
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  v_uv = p;
#if defined(AT_FAR_PLANE) && AT_FAR_PLANE
  gl_Position = vec4(p * 2.0 - 1.0, 1.0, 1.0);
#else
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
#endif
}
