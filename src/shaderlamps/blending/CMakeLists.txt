sl_add_module(
  NAME blending
  SOURCES blend.cc coverage.cc distance_field.cc
  DEPS shaderlamps_core shaderlamps_image shaderlamps_geometry
  TESTS blend_test.cc coverage_test.cc distance_field_test.cc
)
