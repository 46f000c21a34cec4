# The example projects are embedded so that `shaderlamps demo` needs no data files.
set(SL_EXAMPLES
  ${PROJECT_SOURCE_DIR}/examples/palace_3proj.json
  ${PROJECT_SOURCE_DIR}/examples/vase_2proj.json
  ${PROJECT_SOURCE_DIR}/examples/wall_occluder_2proj.json)
set(SL_EMBEDDED_EXAMPLES ${CMAKE_CURRENT_BINARY_DIR}/embedded_examples.cc)
string(REPLACE ";" "|" SL_EXAMPLE_LIST "${SL_EXAMPLES}")
add_custom_command(
  OUTPUT ${SL_EMBEDDED_EXAMPLES}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${SL_EMBEDDED_EXAMPLES} -DINPUTS=${SL_EXAMPLE_LIST}
          -DFUNCTION=EmbeddedExampleProjects -DHEADER=shaderlamps/pipeline/demo_projects.h
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  DEPENDS ${SL_EXAMPLES} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  VERBATIM
  COMMENT "Embedding example projects")

sl_add_module(
  NAME pipeline
  SOURCES blend_job.cc demo_projects.cc evaluate_job.cc frames_source.cc physical_scene.cc render_job.cc report.cc
          simulate_job.cc svg_plot.cc ${SL_EMBEDDED_EXAMPLES}
  DEPS shaderlamps_simulate shaderlamps_render shaderlamps_shading shaderlamps_blending shaderlamps_calibration
       shaderlamps_scene shaderlamps_geometry shaderlamps_image shaderlamps_core
  TESTS blend_job_test.cc frames_source_test.cc physical_scene_test.cc render_job_test.cc simulate_job_test.cc svg_plot_test.cc
)
