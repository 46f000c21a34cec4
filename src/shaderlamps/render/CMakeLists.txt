# The only module that includes OpenGL. Shaders are real files, embedded at build time.
set(SL_SHADERS
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/albedo.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/coverage.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/depth.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/encode.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/frame.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/fullscreen.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/mesh.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/response.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/shading.glsl)
set(SL_EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cc)
string(REPLACE ";" "|" SL_SHADER_LIST "${SL_SHADERS}")
add_custom_command(
  OUTPUT ${SL_EMBEDDED_SHADERS}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${SL_EMBEDDED_SHADERS} -DINPUTS=${SL_SHADER_LIST}
          -DFUNCTION=EmbeddedShaderSources -DHEADER=shaderlamps/render/shader.h
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  VERBATIM
  DEPENDS ${SL_SHADERS} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  COMMENT "Embedding shaders")

sl_add_module(
  NAME render
  SOURCES gl_context.cc projector_view.cc renderer.cc shader.cc ${SL_EMBEDDED_SHADERS}
  DEPS shaderlamps_blending shaderlamps_shading shaderlamps_geometry shaderlamps_image shaderlamps_core
  PRIVATE_DEPS PkgConfig::EPOXY
  TESTS projector_view_test.cc renderer_test.cc
  TEST_DEPS PkgConfig::EPOXY
)
