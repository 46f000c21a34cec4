sl_add_module(
  NAME image
  SOURCES color.cc colormap.cc image_io.cc metrics.cc procedural_texture.cc texture_sampling.cc
  DEPS shaderlamps_core
  PRIVATE_DEPS PNG::PNG OpenEXR::OpenEXR
  TESTS color_test.cc image_io_test.cc metrics_test.cc procedural_texture_test.cc
        texture_sampling_test.cc
)
