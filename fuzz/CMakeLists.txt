# libFuzzer targets, one per loader (SL_FUZZ=ON, clang). scripts/fuzz builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SL_FUZZ needs clang: CXX=clang++ cmake -DSL_FUZZ=ON ...")
endif()

function(sl_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

sl_add_fuzzer(mesh_import_fuzz shaderlamps_geometry)
sl_add_fuzzer(png_fuzz shaderlamps_image)
sl_add_fuzzer(exr_fuzz shaderlamps_image)
sl_add_fuzzer(project_json_fuzz shaderlamps_scene)
sl_add_fuzzer(csv_fuzz shaderlamps_core)
