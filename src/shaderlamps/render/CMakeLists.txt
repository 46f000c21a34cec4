# The only module that includes OpenGL. Shaders are real files, embedded at build time.
set(SL_SHADERS
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/albedo.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/coverage.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/depth.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/encode.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/frame.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/gbuffer.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/fullscreen.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/mesh.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/present.frag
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
  SOURCES gl_context.cc gl_objects.cc gl_window.cc material_textures.cc program_variants.cc projector_view.cc renderer.cc shader.cc ${SL_EMBEDDED_SHADERS}
  DEPS shaderlamps_blending shaderlamps_shading shaderlamps_geometry shaderlamps_image shaderlamps_core
  PRIVATE_DEPS PkgConfig::EPOXY PkgConfig::GLFW
  TESTS gl_context_test.cc material_textures_test.cc projector_view_test.cc renderer_test.cc shader_test.cc
  TEST_DEPS PkgConfig::EPOXY
)
if(SL_BUILD_TESTS)
  # shader_test.cc checks every shader variant with glslang, the GLSL reference compiler.
  target_compile_definitions(shaderlamps_render_test PRIVATE SL_GLSLANG_VALIDATOR="${SL_GLSLANG_VALIDATOR}")
endif()

# The window tests need a display: one ctest entry that runs them under Xvfb (a 24-bit
# screen; the server's built-in fonts, so that no font package is needed; -noreset, as
# Xvfb otherwise resets when its last client leaves, and a test that opens the display
# again meanwhile finds none), outside gtest_discover_tests, which would list and run them
# without one.
if(SL_BUILD_TESTS)
  add_executable(shaderlamps_render_window_test gl_window_test.cc x11_readback_for_tests.cc)
  target_link_libraries(shaderlamps_render_window_test PRIVATE shaderlamps_render X11::X11 GTest::gtest GTest::gtest_main)
  target_compile_definitions(shaderlamps_render_window_test PRIVATE SL_SOURCE_DIR="${SL_SOURCE_DIR}")
  sl_apply_common_options(shaderlamps_render_window_test)
  add_test(NAME GlWindow.UnderXvfb
           COMMAND ${SL_XVFB_RUN} -a -s "-noreset -fp built-ins -screen 0 640x480x24" $<TARGET_FILE:shaderlamps_render_window_test>)
  set_tests_properties(GlWindow.UnderXvfb PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0" TIMEOUT 120)
endif()
