# Where `cmake --install` puts the files the program reads at run time (the plot script), relative
# to the prefix; the build tree keeps them at the same place relative to its programs.
set(UMBRA_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/umbra)

# Project warnings, linked PRIVATE into every target so they never leak to consumers.
add_library(umbra_warnings INTERFACE)
target_compile_options(umbra_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
# CI builds with UMBRA_WERROR: the Release build with GCC 12 (tools/setup.sh test) and the fuzz
# build with Clang 14 (tools/ci_robustness.sh, tools/fuzz.sh), so no warning of either comes back.
# Not the GCC sanitizer builds: GCC's manual recommends against -Werror with sanitizers, whose
# instrumentation raises false positives. Off by default and for `tools/setup.sh run`: another
# compiler warns about other things, which must not stop a user building.
option(UMBRA_WERROR "Treat the project's warnings as errors (CI)" OFF)
if(UMBRA_WERROR)
  target_compile_options(umbra_warnings INTERFACE -Werror)
endif()

# Sanitizers (UMBRA_SANITIZE: none, address = ASan + UBSan, thread = TSan), carried by umbra_warnings
# so every target of ours is instrumented and every program of ours links the runtime. UBSan does
# not recover: a finding fails the test instead of scrolling past. Embree and TBB are Debian's
# uninstrumented libraries; tests/sanitizers/ holds the suppressions for them.
add_library(umbra_sanitize INTERFACE)
if(UMBRA_SANITIZE STREQUAL "address")
  set(umbra_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=all)
elseif(UMBRA_SANITIZE STREQUAL "thread")
  set(umbra_sanitize_flags -fsanitize=thread)
elseif(NOT UMBRA_SANITIZE STREQUAL "none")
  message(FATAL_ERROR "UMBRA_SANITIZE must be none, address or thread, not '${UMBRA_SANITIZE}'")
endif()
if(umbra_sanitize_flags)
  target_compile_options(umbra_sanitize INTERFACE ${umbra_sanitize_flags} -fno-omit-frame-pointer)
  target_link_options(umbra_sanitize INTERFACE ${umbra_sanitize_flags})
  target_compile_definitions(umbra_sanitize INTERFACE UMBRA_SANITIZE_${UMBRA_SANITIZE}=1)
endif()
# Fuzzing (tests/fuzz, clang only): coverage instrumentation for libFuzzer in everything we build.
if(UMBRA_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UMBRA_BUILD_FUZZ needs clang++ (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  target_compile_options(umbra_sanitize INTERFACE -fsanitize=fuzzer-no-link)
endif()
target_link_libraries(umbra_warnings INTERFACE umbra_sanitize)

# Precompiled headers (build time only). Two thirds of a file's compile time in Release is parsing,
# and most of that is the same third-party headers (Eigen, nlohmann/json, GoogleTest, Beast): each
# library of several files, and the test programs together, parse them once per build instead of
# once per file. A file still has to include what it uses: the installed-package test
# (tests/install) builds examples/cpp against the installed headers alone, and -DUMBRA_PCH=OFF
# builds every file on its own includes. Every tree of CI uses them (Release, ASan and the fuzz
# tree): the fuzz tree's Clang build of the libraries took 726 s of CPU without them.
option(UMBRA_PCH "Precompile the third-party headers most files include (build time only)" ON)
set(UMBRA_PCH_STD <algorithm> <array> <cmath> <cstddef> <cstdint> <functional> <limits> <map> <memory>
                  <optional> <ostream> <sstream> <stdexcept> <string> <string_view> <utility> <vector>)
# A library's own files: the standard headers, Eigen (every library's interface shows it through
# umbra::model) and, for a library that links it, nlohmann/json.
function(umbra_library_pch target)
  if(NOT UMBRA_PCH)
    return()
  endif()
  set(headers ${UMBRA_PCH_STD} <Eigen/Core> ${ARGN})
  get_target_property(links ${target} LINK_LIBRARIES)
  if("nlohmann_json::nlohmann_json" IN_LIST links)
    list(APPEND headers <nlohmann/json.hpp>)
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
endfunction()

# umbra_add_library(NAME model SRCS a.cpp ... DEPS pub... PRIVATE_DEPS priv...)
# Creates target umbra_<NAME> with alias umbra::<NAME>; public headers live in <folder>/include.
function(umbra_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target umbra_${ARG_NAME})
  add_library(${target} STATIC ${ARG_SRCS})
  add_library(umbra::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # umbra_warnings only in this build: a static library's private links reach whoever links it, and
  # an installed library's users (cmake/umbra_install.cmake) get neither our warnings nor a sanitizer.
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} $<BUILD_INTERFACE:umbra_warnings>)
  # One file gains nothing from a header precompiled for it alone.
  list(LENGTH ARG_SRCS count)
  if(count GREATER 2)
    umbra_library_pch(${target})
  endif()
endfunction()

# umbra_add_test(NAME mesh SRCS mesh_test.cpp DEPS umbra::model)
function(umbra_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS" ${ARGN})
  set(target ${ARG_NAME}_test)
  add_executable(${target} ${ARG_SRCS})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} GTest::gtest_main umbra_warnings)
  target_compile_definitions(${target} PRIVATE UMBRA_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  # The test programs share one precompiled header, umbra_test_support's (tests/CMakeLists.txt):
  # same compiler flags, and the per-program definitions appear in none of its headers.
  if(UMBRA_PCH)
    target_precompile_headers(${target} REUSE_FROM umbra_test_support)
  endif()
  if(UMBRA_SANITIZE STREQUAL "address")
    # Under ASan + UBSan a test program takes up to 1 s of CPU to start, against 0.03 s in Release:
    # the dynamic linker binds the symbols of up to 268 libraries (OpenImageIO's) through the
    # sanitizer's runtime, and ASan registers and poisons every global. One process per test case
    # spent about 170 s of the stage's CPU on starting programs, and a minute more listing their
    # cases at build time. So the sanitizer suite runs each program once, all its cases in that
    # process (gtest names every case that fails); the Release suite keeps a ctest entry per case.
    add_test(NAME ${target} COMMAND ${target})
    set_tests_properties(${target} PROPERTIES TIMEOUT 1500)
  else()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()
