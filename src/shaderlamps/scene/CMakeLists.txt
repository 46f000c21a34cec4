sl_add_module(
  NAME scene
  SOURCES project.cc
  DEPS shaderlamps_core shaderlamps_geometry
  TESTS project_test.cc
)
