sl_add_module(
  NAME shading
  SOURCES appearance.cc shading.cc
  DEPS shaderlamps_scene shaderlamps_image shaderlamps_geometry shaderlamps_core
  TESTS appearance_test.cc shading_test.cc
)
