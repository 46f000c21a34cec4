# Helpers that give every module the same shape: one library, its tests beside it.

set(SL_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports maybe-uninitialized inside Eigen's inlined SSE code (JacobiSVD singular
  # values, fixed-size products): false positives that -Werror would turn into failures.
  list(APPEND SL_WARNINGS -Wno-maybe-uninitialized)
  # GCC 12 also reports -Wrestrict inside libstdc++'s std::string code at -O3 (bug 105651).
  list(APPEND SL_WARNINGS -Wno-restrict)
endif()
if(SL_WERROR)
  list(APPEND SL_WARNINGS -Werror)
endif()

# Math functions need not set errno and floating-point operations need not keep exception
# flags exact (nothing reads either): sqrt stays an instruction and loops with comparisons
# and selects vectorise. Values are unchanged (no reassociation, no contraction).
set(SL_CODEGEN -fno-math-errno -fno-trapping-math)

function(sl_apply_common_options target)
  target_compile_options(${target} PRIVATE ${SL_WARNINGS} ${SL_CODEGEN})
  if(SL_ASAN)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
    # Eigen allocates with its own aligned malloc under AddressSanitizer, where Debian's
    # static Ceres (built without it) frees Eigen memory with free(): the templates the
    # linker merges then mix the two (ASan reports a bad free in Ceres' covariance). glibc's
    # malloc is 16-byte aligned, all that Eigen needs here.
    target_compile_definitions(${target} PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endfunction()

# sl_add_module(NAME name SOURCES ... [DEPS ...] [PRIVATE_DEPS ...] [TESTS ...] [TEST_DEPS ...])
# Builds library shaderlamps_<name> from SOURCES and one gtest executable per module from
# TESTS (registered with ctest by gtest_discover_tests).
function(sl_add_module)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS;TESTS;TEST_DEPS" ${ARGN})
  set(lib shaderlamps_${ARG_NAME})
  add_library(${lib} STATIC ${ARG_SOURCES})
  target_include_directories(${lib} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${lib} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  sl_apply_common_options(${lib})
  if(SL_BUILD_TESTS AND ARG_TESTS)
    set(test_exe ${lib}_test)
    add_executable(${test_exe} ${ARG_TESTS})
    target_link_libraries(${test_exe} PRIVATE ${lib} ${ARG_TEST_DEPS} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${test_exe} PRIVATE
      SL_SHARED_DATA_DIR="${SL_SHARED_DATA_DIR}" SL_SOURCE_DIR="${SL_SOURCE_DIR}"
      SL_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test_output")
    sl_apply_common_options(${test_exe})
    include(GoogleTest)
    gtest_discover_tests(${test_exe} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
endfunction()
