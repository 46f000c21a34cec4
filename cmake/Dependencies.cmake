# Every third-party dependency of shaderlamps is found here, and only here.
# All of them are Debian packages (see scripts/install-deps); nothing is downloaded.

find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp 5 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Ceres 2 REQUIRED)
find_package(PNG REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)

if(SL_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
