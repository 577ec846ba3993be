cmake_minimum_required(VERSION 3.25)
project(umbra VERSION 0.1.0 LANGUAGES CXX)

option(UMBRA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(UMBRA_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(UMBRA_SANITIZE none CACHE STRING "Sanitizer build: none, address (ASan + UBSan) or thread (TSan)")
set_property(CACHE UMBRA_SANITIZE PROPERTY STRINGS none address thread)
option(UMBRA_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang++)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# All dependencies are Debian packages found through their imported targets; nothing is downloaded.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)  # -> assimp::assimp (Debian 12: 5.2.5)
# OpenImageIO's Debian CMake config names a non-existent OpenCV include path; its pkg-config file is right.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)
# NetCDF-4 tables (`umbra run --format netcdf`): Debian's libnetcdf-dev, C API <netcdf.h>.
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET GLOBAL netcdf)

include(GNUInstallDirs)
include(cmake/umbra_helpers.cmake)

add_subdirectory(core)
add_subdirectory(raytrace)
add_subdirectory(projection)
add_subdirectory(tools)
# The version header and what `cmake --install` installs (find_package(Umbra)), after the targets.
include(cmake/umbra_install.cmake)

if(UMBRA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(UMBRA_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(UMBRA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
