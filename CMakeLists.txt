cmake_minimum_required(VERSION 3.25)
project(shaderlamps VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SL_WERROR "Treat warnings as errors (on in CI)" OFF)
option(SL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SL_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SL_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(SL_ASAN "Build with AddressSanitizer and UBSan" OFF)

include(cmake/Dependencies.cmake)
include(cmake/ShaderlampsHelpers.cmake)

if(SL_BUILD_TESTS)
  enable_testing()
endif()

# Data that nobody on this project made lives beside the checkout (../shared/data).
get_filename_component(SL_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(SL_SOURCE_DIR "${CMAKE_SOURCE_DIR}")

add_subdirectory(src/shaderlamps/core)
add_subdirectory(src/shaderlamps/image)
add_subdirectory(src/shaderlamps/geometry)
add_subdirectory(src/shaderlamps/scene)
add_subdirectory(src/shaderlamps/cli)
if(SL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SL_FUZZ)
  add_subdirectory(fuzz)
endif()
