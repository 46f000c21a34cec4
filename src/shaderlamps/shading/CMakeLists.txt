sl_add_module(
  NAME shading
  SOURCES shading.cc
  DEPS shaderlamps_scene shaderlamps_geometry shaderlamps_core
  TESTS shading_test.cc
)
