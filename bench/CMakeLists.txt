# Google Benchmark programs. Run them from a Release build; results go to docs/performance.md.
function(sl_add_benchmark name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE SL_SHARED_DATA_DIR="${SL_SHARED_DATA_DIR}")
  sl_apply_common_options(${name})
endfunction()

sl_add_benchmark(geometry_bench shaderlamps_geometry)
sl_add_benchmark(calibration_bench shaderlamps_calibration)
sl_add_benchmark(blending_bench shaderlamps_blending)
sl_add_benchmark(render_bench shaderlamps_pipeline shaderlamps_render)
target_compile_definitions(render_bench PRIVATE SL_SOURCE_DIR="${SL_SOURCE_DIR}")
sl_add_benchmark(simulate_bench shaderlamps_simulate)
