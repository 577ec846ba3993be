# The Python module `umbra` (pybind11): the extension `_umbra` plus the pure-Python package around
# it, laid out in <build>/python/umbra so that `PYTHONPATH=<build>/python python3 -c "import umbra"`
# works from the build tree. It wraps the run API of umbra::scenario and re-implements nothing.
#
# UMBRA_PYTHON picks the interpreter the module is built for. Its default is Debian's
# /usr/bin/python3, the one python3-numpy, python3-pandas and python3-pybind11 are installed for,
# whatever other python3 comes first on PATH.
set(UMBRA_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter the umbra module is built for")

# The default: ON when pybind11 and a matching Python with NumPy are there. A sanitized or fuzzing
# build leaves it OFF: an instrumented extension cannot be loaded by an uninstrumented python3.
if(NOT DEFINED UMBRA_BUILD_PYTHON)
  set(umbra_python_default OFF)
  if(UMBRA_SANITIZE STREQUAL "none" AND NOT UMBRA_BUILD_FUZZ)
    set(Python3_EXECUTABLE "${UMBRA_PYTHON}")
    find_package(Python3 3.11 QUIET COMPONENTS Interpreter Development.Module NumPy)
    if(Python3_FOUND)
      find_package(pybind11 CONFIG QUIET)
      if(pybind11_FOUND)
        set(umbra_python_default ON)
      endif()
    endif()
  endif()
  if(NOT umbra_python_default)
    message(STATUS "umbra Python module: off (needs pybind11-dev, python3-dev and python3-numpy for ${UMBRA_PYTHON}; "
                   "not built in sanitizer or fuzzing builds)")
  endif()
endif()
option(UMBRA_BUILD_PYTHON "Build the Python module (tools/python)" ${umbra_python_default})
if(NOT UMBRA_BUILD_PYTHON)
  return()
endif()

set(Python3_EXECUTABLE "${UMBRA_PYTHON}")
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 CONFIG REQUIRED)
message(STATUS "umbra Python module: for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")

# The libraries are static; an extension module is a shared object, so everything linked into it
# must be position-independent code.
set_target_properties(umbra_model umbra_flight umbra_scenario umbra_raytrace umbra_projection umbra_output
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(UMBRA_PYTHON_PACKAGE_DIR "${PROJECT_BINARY_DIR}/python/umbra")

pybind11_add_module(umbra_python src/module.cpp src/errors.cpp src/arguments.cpp src/convert.cpp src/scenario.cpp
                    src/panel.cpp src/snapshot.cpp src/compare.cpp src/run.cpp src/steps.cpp src/srp_table.cpp)
# pybind11 links the module with -flto, whose code generation GCC then runs in one process and
# warns about it ("using serial compilation of 7 LTRANS jobs"); =auto runs it on make's jobs.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_link_options(umbra_python PRIVATE -flto=auto)
endif()
# umbra::output for the snapshot's faces and SRP in the very form the CLI prints them (faces_to_json).
target_link_libraries(umbra_python PRIVATE umbra::scenario umbra::output nlohmann_json::nlohmann_json TBB::tbb umbra_warnings)
target_include_directories(umbra_python PRIVATE src)
set_target_properties(umbra_python PROPERTIES
  OUTPUT_NAME _umbra
  LIBRARY_OUTPUT_DIRECTORY "${UMBRA_PYTHON_PACKAGE_DIR}")

# The package's Python files, copied next to the extension at build time.
set(umbra_python_sources __init__.py __init__.pyi _progress.py py.typed)
set(umbra_python_copies)
foreach(f IN LISTS umbra_python_sources)
  add_custom_command(OUTPUT "${UMBRA_PYTHON_PACKAGE_DIR}/${f}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/umbra/${f}" "${UMBRA_PYTHON_PACKAGE_DIR}/${f}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/umbra/${f}"
    COMMENT "umbra Python package: ${f}")
  list(APPEND umbra_python_copies "${UMBRA_PYTHON_PACKAGE_DIR}/${f}")
endforeach()
add_custom_target(umbra_python_files ALL DEPENDS ${umbra_python_copies})
add_dependencies(umbra_python umbra_python_files)
