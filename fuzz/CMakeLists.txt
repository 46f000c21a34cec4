# libFuzzer targets, one per loader (SL_FUZZ=ON, clang), and their replay programs
# (SL_FUZZ_REPLAY=ON, any compiler, no sanitizers: a campaign's logged inputs under valgrind).
# scripts/fuzz builds and runs them.
if(SL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SL_FUZZ needs clang: CXX=clang++ cmake -DSL_FUZZ=ON ...")
  endif()
endif()

function(sl_add_fuzzer name)
  if(SL_FUZZ)
    add_executable(${name} ${name}.cc)
    target_link_libraries(${name} PRIVATE ${ARGN})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
  if(SL_FUZZ_REPLAY)
    add_executable(${name}_replay ${name}.cc replay_main.cc)
    target_link_libraries(${name}_replay PRIVATE ${ARGN})
  endif()
endfunction()

sl_add_fuzzer(mesh_import_fuzz shaderlamps_geometry)
sl_add_fuzzer(png_fuzz shaderlamps_image)
sl_add_fuzzer(exr_fuzz shaderlamps_image)
sl_add_fuzzer(project_json_fuzz shaderlamps_scene)
sl_add_fuzzer(csv_fuzz shaderlamps_core)
