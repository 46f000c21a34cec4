sl_add_module(
  NAME pipeline
  SOURCES blend_job.cc physical_scene.cc render_job.cc simulate_job.cc svg_plot.cc
  DEPS shaderlamps_simulate shaderlamps_render shaderlamps_shading shaderlamps_blending shaderlamps_scene shaderlamps_geometry shaderlamps_image shaderlamps_core
  TESTS blend_job_test.cc render_job_test.cc simulate_job_test.cc svg_plot_test.cc
)
