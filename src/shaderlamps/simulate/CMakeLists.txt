sl_add_module(
  NAME simulate
  SOURCES simulator.cc view_metrics.cc
  DEPS shaderlamps_shading shaderlamps_geometry shaderlamps_image shaderlamps_core
  TESTS simulator_test.cc
)
