# The installed package as a C++ user meets it (ctest `install_consumer`, tests/CMakeLists.txt):
# `cmake --install` this build into a scratch prefix, build examples/cpp against it with
# find_package(Umbra), run it, and check it prints every panel of the default scenario with a lit
# fraction in [0, 1]; then the installed program draws a run's curves with the installed plot script.
#   cmake -DBUILD=<build dir> -DSOURCE=<source dir> -DWORK=<scratch dir> -DCXX=<compiler> -P consumer_test.cmake
foreach(var BUILD SOURCE WORK CXX)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "consumer_test.cmake: -D${var}=... is required")
  endif()
endforeach()
set(prefix "${WORK}/prefix")
unset(ENV{UMBRA_PLOT_SCRIPT})  # the installed program must find its own
file(REMOVE_RECURSE "${WORK}")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${what} failed (${status}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install "${BUILD}" --prefix "${prefix}")
foreach(f lib/cmake/Umbra/UmbraConfig.cmake lib/cmake/Umbra/UmbraConfigVersion.cmake include/umbra/version.hpp
          include/umbra/scenario/run.hpp bin/umbra share/umbra/curves.py)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()

# The consumer, configured only with the prefix: nothing of the build or source tree leaks into it.
run("configuring examples/cpp" ${CMAKE_COMMAND} -S "${SOURCE}/examples/cpp" -B "${WORK}/build"
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_COMPILER=${CXX}" "-DCMAKE_PREFIX_PATH=${prefix}")
run("building examples/cpp" ${CMAKE_COMMAND} --build "${WORK}/build")
run("lit_fractions" "${WORK}/build/lit_fractions")
set(printed "${out}")
message(STATUS "lit_fractions:\n${printed}")

# Every panel of the default scenario (as the installed program prints it), once, in [0, 1].
run("umbra scenario --print-default" "${prefix}/bin/umbra" scenario --print-default)
string(JSON panel_count LENGTH "${out}" panels)
math(EXPR last "${panel_count} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${out}" panels ${i} name)
  if(NOT printed MATCHES "(^|\n)${name}\t([0-9.]+)\n")
    message(FATAL_ERROR "lit_fractions printed no line `${name}<TAB>fraction`")
  endif()
  set(fraction "${CMAKE_MATCH_2}")
  if(fraction LESS 0 OR fraction GREATER 1)
    message(FATAL_ERROR "${name}: lit fraction ${fraction} is outside [0, 1]")
  endif()
endforeach()
string(REGEX MATCHALL "\n[^#\n][^\n]*" lines "\n${printed}")
list(LENGTH lines line_count)
if(NOT line_count EQUAL panel_count)
  message(FATAL_ERROR "lit_fractions printed ${line_count} panel lines for ${panel_count} panels")
endif()

# The installed program finds the installed plot script (share/umbra beside bin/): a one-step run.
run("umbra run" "${prefix}/bin/umbra" run "${SOURCE}/examples/fixed_sun_snapshot.json" --out "${WORK}/run")
if(err MATCHES "plot script" OR NOT EXISTS "${WORK}/run/curves/lit_area.png")
  message(FATAL_ERROR "the installed umbra drew no curves:\n${err}")
endif()
