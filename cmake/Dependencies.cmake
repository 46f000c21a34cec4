# Every third-party dependency of shaderlamps is found here, and only here.
# All of them are Debian packages (see scripts/install-deps); nothing is downloaded.

find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp 5 REQUIRED)
# XML, for the check of a Collada file before Assimp reads it (geometry/mesh_io.cc).
find_package(pugixml 1.11 REQUIRED)
# zlib, for the compressed arrays of a binary FBX file checked before Assimp reads it (geometry/fbx_check.cc).
find_package(ZLIB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Ceres 2 REQUIRED)
find_package(PNG REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
# XXH3, the digests of what frames were made from (core/digest.h).
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
# Windows with an OpenGL context (render/gl_window.h), the live show's output.
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
# gl_window.cc asks GLFW for its X11 display and window (glfw3native.h), whose header includes
# Xlib's and XRandR's: Debian's libglfw3-dev does not pull libxrandr-dev in.
find_package(X11 REQUIRED)
if(NOT X11_Xrandr_FOUND)
  message(FATAL_ERROR "X11/extensions/Xrandr.h not found (GLFW's native X11 header needs it): "
                      "run scripts/install-deps, or install libxrandr-dev")
endif()

if(SL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  # The window tests read what an X server shows (Xlib, found above) and run under Xvfb.
  find_program(SL_XVFB_RUN xvfb-run REQUIRED)
  # The shader tests check every variant with glslang, the GLSL reference compiler.
  find_program(SL_GLSLANG_VALIDATOR glslangValidator)
  if(NOT SL_GLSLANG_VALIDATOR)
    message(FATAL_ERROR "glslangValidator not found (the shader tests need it): "
                        "run scripts/install-deps, or install glslang-tools")
  endif()
endif()
if(SL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# OpenCV is test-only (calibration/opencv_comparison_test.cc compares against
# cv::calibrateCamera and cv::solvePnP). Debian's libopencv-calib3d-dev ships no CMake
# config (that comes with the much larger libopencv-dev), so the two libraries are found
# directly.
if(SL_BUILD_TESTS)
  find_path(SL_OPENCV_INCLUDE_DIR opencv2/calib3d.hpp PATH_SUFFIXES opencv4 REQUIRED)
  find_library(SL_OPENCV_CORE_LIBRARY opencv_core REQUIRED)
  find_library(SL_OPENCV_CALIB3D_LIBRARY opencv_calib3d REQUIRED)
  add_library(sl_opencv_calib3d INTERFACE)
  target_include_directories(sl_opencv_calib3d SYSTEM INTERFACE ${SL_OPENCV_INCLUDE_DIR})
  target_link_libraries(sl_opencv_calib3d INTERFACE ${SL_OPENCV_CALIB3D_LIBRARY} ${SL_OPENCV_CORE_LIBRARY})
endif()
