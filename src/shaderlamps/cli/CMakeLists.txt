sl_add_module(
  NAME cli
  SOURCES arguments.cc blend_command.cc calibrate_command.cc demo_command.cc evaluate_command.cc inspect_command.cc render_command.cc simulate_command.cc
  DEPS shaderlamps_pipeline shaderlamps_calibration shaderlamps_scene shaderlamps_geometry shaderlamps_image shaderlamps_core
)

add_executable(shaderlamps main.cc)
target_link_libraries(shaderlamps PRIVATE shaderlamps_cli CLI11::CLI11)
sl_apply_common_options(shaderlamps)
# The binary sits at the top of the build tree: build/shaderlamps.
set_target_properties(shaderlamps PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(SL_BUILD_TESTS)
  add_executable(shaderlamps_cli_test cli_test.cc)
  target_link_libraries(shaderlamps_cli_test PRIVATE shaderlamps_calibration shaderlamps_scene shaderlamps_image GTest::gtest GTest::gtest_main)
  target_compile_definitions(shaderlamps_cli_test PRIVATE
    SL_BINARY="$<TARGET_FILE:shaderlamps>" SL_SOURCE_DIR="${SL_SOURCE_DIR}"
    SL_SHARED_DATA_DIR="${SL_SHARED_DATA_DIR}" SL_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test_output")
  add_dependencies(shaderlamps_cli_test shaderlamps)
  sl_apply_common_options(shaderlamps_cli_test)
  gtest_discover_tests(shaderlamps_cli_test DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
