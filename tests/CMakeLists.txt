# The fixtures the tests share (tests/support/): the random numbers, scenes and allocation counter
# are headers; the comparisons and the refusal checks are compiled once, here.
add_library(umbra_test_support STATIC support/compare.cpp support/input_error.cpp)
target_include_directories(umbra_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(umbra_test_support PUBLIC umbra::model GTest::gtest PRIVATE umbra_warnings)
if(UMBRA_PCH)
  target_precompile_headers(umbra_test_support PRIVATE ${UMBRA_PCH_STD} <filesystem> <fstream> <numbers>
                            <Eigen/Core> <nlohmann/json.hpp> <gtest/gtest.h>)
endif()

# One test program per module, plus cross-validation suites. Each helper call is one line.
#
# Label `non-cpp`: the tests whose subject is not our C++ but the Python module and plot script,
# the HTML report and the browser app in Chromium, the pages of docs/ (curves, docs, python,
# python_pip_install, report_chromium, web_app). They run in the Release suite; the ASan preset
# leaves them out (CMakePresets.json), as the C++ they call is what the other tests run there.
#
# COST on the long tests: ctest starts the costliest first, and a fresh clone has no timings of
# its own (Testing/Temporary/CTestCostData.txt) to order them by, so without it the service and
# docs suites, declared late, would start last and run alone at the end of a -j2 run. The figures
# are roughly their seconds in Release on two idle cores; only their order matters.
umbra_add_test(NAME geometry SRCS geometry_test.cpp DEPS umbra::model)
# The shared fixtures of tests/support/ themselves.
umbra_add_test(NAME support SRCS support_test.cpp DEPS umbra_test_support)
umbra_add_test(NAME mesh SRCS mesh_test.cpp DEPS umbra::model)
umbra_add_test(NAME output_file SRCS output_file_test.cpp DEPS umbra::model)
umbra_add_test(NAME receiver SRCS receiver_test.cpp DEPS umbra::model)
umbra_add_test(NAME srp SRCS srp_test.cpp DEPS umbra::model)
# The Earth's light, panel temperature and the power budget through the scenario and the run (issue 27).
umbra_add_test(NAME earth_run SRCS earth_run_test.cpp DEPS umbra::scenario nlohmann_json::nlohmann_json umbra_test_support)
umbra_add_test(NAME srp_run SRCS srp_run_test.cpp DEPS umbra::scenario nlohmann_json::nlohmann_json umbra_test_support)
# Multiple reflections and re-emission through the scenario and the run (issue 29).
umbra_add_test(NAME srp_bounces SRCS srp_bounces_test.cpp DEPS umbra::scenario nlohmann_json::nlohmann_json umbra_test_support)
target_compile_definitions(srp_bounces_test PRIVATE UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The SRP attitude table and its files, against the snapshot and a SPAD reader of the format's definition.
umbra_add_test(NAME srp_table SRCS srp_table_test.cpp DEPS umbra::scenario TBB::tbb umbra_test_support)
umbra_add_test(NAME scenario SRCS scenario_test.cpp DEPS umbra::scenario nlohmann_json::nlohmann_json umbra_test_support)
# Every enum name table (enum_names.hpp) of model, flight, scenario and raytrace.
umbra_add_test(NAME enum_names SRCS enum_names_test.cpp DEPS umbra::scenario umbra::raytrace)
umbra_add_test(NAME cli SRCS cli_test.cpp DEPS umbra::tools PkgConfig::OIIO nlohmann_json::nlohmann_json umbra_test_support)
target_compile_definitions(cli_test PRIVATE UMBRA_EXE="$<TARGET_FILE:umbra>" UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_test umbra)
# `umbra run` under mpirun (issue 17): 2 and 3 ranks against one process, and a killed rank; and
# spacecraft that carry state (issue 27: thermal panels, a power_system) on 1 to 3 ranks, mixed
# with stateless ones in a constellation, and resumed after a run cut short.
if(UMBRA_MPI)
  add_test(NAME mpi_run COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cluster/mpi_run_test.sh $<TARGET_FILE:umbra>
                                   ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_run_out)
  # Label `release-only`: the sanitizer stage leaves it out (CMakePresets.json). Under ASan its
  # eleven mpirun and umbra runs of issue 17 took ~150 s on both cores (30 s in Release), a third
  # of that stage's test time, for code that is the single-process run's plus the rank exchange;
  # the nine runs that carry state add a quarter (11 s of its 43 s of CPU in Release). The Release
  # suite runs it on every CI run. The cap leaves room for a loaded machine.
  set_tests_properties(mpi_run PROPERTIES TIMEOUT 420 PROCESSORS 2 COST 25 LABELS release-only)
endif()
umbra_add_test(NAME cluster_partition SRCS cluster_partition_test.cpp DEPS umbra::cluster umbra::scenario)
# Constellations (issue 17): Walker delta and TLE-file constellations in the scenario.
umbra_add_test(NAME constellation SRCS constellation_test.cpp DEPS umbra::scenario nlohmann_json::nlohmann_json umbra_test_support)
target_compile_definitions(constellation_test PRIVATE UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_add_test(NAME attitude SRCS attitude_test.cpp DEPS umbra::flight)
umbra_add_test(NAME raytrace SRCS raytrace_test.cpp DEPS umbra::raytrace TBB::tbb umbra_test_support)
umbra_add_test(NAME raytrace_faces SRCS raytrace_faces_test.cpp DEPS umbra::raytrace TBB::tbb umbra_test_support)
# Multiple reflections (issue 29): the tracer against closed forms; its sampler from inside the wall.
umbra_add_test(NAME reflection SRCS reflection_test.cpp DEPS umbra::raytrace TBB::tbb umbra_test_support)
target_include_directories(reflection_test PRIVATE ${PROJECT_SOURCE_DIR}/raytrace/src)
# The raytrace module's private Embree wrappers, tested from inside its wall (hence its src/ dir).
umbra_add_test(NAME embree_handles SRCS embree_handles_test.cpp DEPS umbra::raytrace embree)
target_include_directories(embree_handles_test PRIVATE ${PROJECT_SOURCE_DIR}/raytrace/src)
# The projection module's parts, tested from inside its wall through its private headers.
umbra_add_test(NAME clip SRCS clip_test.cpp DEPS umbra_projection_internal)
umbra_add_test(NAME panel_frame SRCS panel_frame_test.cpp DEPS umbra_projection_internal umbra_test_support)
umbra_add_test(NAME silhouette SRCS silhouette_test.cpp DEPS umbra_projection_internal)
umbra_add_test(NAME cell_coverage SRCS cell_coverage_test.cpp DEPS umbra_projection_internal)
umbra_add_test(NAME projection SRCS projection_test.cpp DEPS umbra_projection_internal)
# Face receivers (issue 18), against a reference built on Clipper directly.
umbra_add_test(NAME projection_faces SRCS projection_faces_test.cpp DEPS umbra::projection PkgConfig::POLYCLIPPING)
umbra_add_test(NAME time SRCS time_test.cpp DEPS umbra::flight PkgConfig::ERFA)
umbra_add_test(NAME sun SRCS sun_test.cpp DEPS umbra::flight PkgConfig::ERFA)
umbra_add_test(NAME orbit SRCS orbit_test.cpp DEPS umbra::flight)
umbra_add_test(NAME simulation SRCS simulation_test.cpp DEPS umbra::scenario umbra::raytrace umbra::projection TBB::tbb umbra_test_support)
umbra_add_test(NAME eclipse SRCS eclipse_test.cpp DEPS umbra::flight)
umbra_add_test(NAME earth_radiation SRCS earth_radiation_test.cpp DEPS umbra::flight umbra_test_support)
umbra_add_test(NAME earth_light SRCS earth_light_test.cpp DEPS umbra::raytrace umbra::projection umbra::flight TBB::tbb umbra_test_support)
umbra_add_test(NAME earth_radiation_pressure SRCS earth_radiation_pressure_test.cpp DEPS umbra::projection umbra::flight umbra_test_support)
umbra_add_test(NAME thermal SRCS thermal_test.cpp DEPS umbra::flight umbra_test_support)
umbra_add_test(NAME power_budget SRCS power_budget_test.cpp DEPS umbra::flight umbra_test_support)
umbra_add_test(NAME cross_validation SRCS cross_validation_test.cpp DEPS umbra::raytrace umbra_projection_internal umbra::scenario umbra::flight)
umbra_add_test(NAME raytrace_adaptive SRCS raytrace_adaptive_test.cpp DEPS umbra::raytrace TBB::tbb umbra_test_support)
umbra_add_test(NAME run_resume SRCS run_resume_test.cpp DEPS umbra::tools nlohmann_json::nlohmann_json umbra_test_support)
target_compile_definitions(run_resume_test PRIVATE UMBRA_EXE="$<TARGET_FILE:umbra>" UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(run_resume_test umbra)
umbra_add_test(NAME oem SRCS oem_test.cpp DEPS umbra::scenario umbra_test_support)
umbra_add_test(NAME aem SRCS aem_test.cpp DEPS umbra::flight umbra_test_support)
umbra_add_test(NAME tle SRCS tle_test.cpp DEPS umbra::scenario umbra_test_support)
umbra_add_test(NAME sgp4 SRCS sgp4_test.cpp DEPS umbra::flight PkgConfig::ERFA)
umbra_add_test(NAME power SRCS power_test.cpp DEPS umbra::scenario TBB::tbb)
umbra_add_test(NAME panel_power SRCS panel_power_test.cpp DEPS umbra::scenario nlohmann_json::nlohmann_json umbra_test_support)
target_compile_definitions(panel_power_test PRIVATE UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
umbra_add_test(NAME mesh_import SRCS mesh_import_test.cpp DEPS umbra::scenario umbra::raytrace umbra::projection nlohmann_json::nlohmann_json umbra_test_support)
# Pictures (issue 8): the renderer against known pictures and the exact solver; the report in a browser.
umbra_add_test(NAME render SRCS render_test.cpp DEPS umbra::tools umbra::raytrace umbra::projection PkgConfig::OIIO TBB::tbb umbra_test_support)
# The render command's frames (tools/src/render_command.cpp), from inside the CLI's wall.
target_include_directories(render_test PRIVATE ${PROJECT_SOURCE_DIR}/tools/src)
add_test(NAME report_chromium COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:umbra>
                                      ${CMAKE_CURRENT_BINARY_DIR}/report_test_out)
set_tests_properties(report_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS non-cpp COST 20)
# The curves (tools/plot/curves.py) and the report's electrical table (issue 13), with the interpreter
# `umbra run` draws the curves with: Debian's, where python3-matplotlib is installed.
find_program(UMBRA_PLOT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(UMBRA_PLOT_PYTHON)
  execute_process(COMMAND ${UMBRA_PLOT_PYTHON} -c "import pytest, pandas, matplotlib" RESULT_VARIABLE umbra_no_plot_deps
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(NOT UMBRA_PLOT_PYTHON OR umbra_no_plot_deps)
  message(STATUS "Curves tests: off (python3-pytest, python3-pandas and python3-matplotlib are needed)")
else()
  add_test(NAME curves COMMAND ${UMBRA_PLOT_PYTHON} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/plot -q -p no:cacheprovider
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(curves PROPERTIES TIMEOUT 600 LABELS non-cpp COST 30
                       ENVIRONMENT "UMBRA_EXE=$<TARGET_FILE:umbra>;PYTHONDONTWRITEBYTECODE=1")
endif()
# Robustness (issue 7): numerical edge cases and limits through both solvers; the fuzzers' past
# crash inputs and seed corpora replayed through the fuzz targets' own entry points.
umbra_add_test(NAME edge_cases SRCS edge_cases_test.cpp DEPS umbra::scenario umbra::raytrace umbra::projection umbra_test_support)
# The finite solar disk (issue 9): penumbrae through both solvers, the quadrature, the scenario keys.
umbra_add_test(NAME sun_disk SRCS sun_disk_test.cpp DEPS umbra::tools umbra::raytrace umbra::projection nlohmann_json::nlohmann_json umbra_test_support)
find_package(Boost 1.74 CONFIG REQUIRED)
umbra_add_test(NAME fuzz_regressions
  SRCS fuzz_regressions_test.cpp fuzz/fuzz_scenario.cpp fuzz/fuzz_mesh.cpp fuzz/fuzz_clip.cpp fuzz/fuzz_tle.cpp
       fuzz/fuzz_oem.cpp fuzz/fuzz_aem.cpp fuzz/fuzz_serve.cpp
  DEPS umbra::scenario umbra_projection_internal umbra::serve Boost::headers umbra_test_support)
target_compile_definitions(fuzz_regressions_test PRIVATE UMBRA_FUZZ_NO_MAIN=1 UMBRA_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")
# The run API that every front end calls (issue 12): resolver, instants, step stream, summary.
umbra_add_test(NAME run_api SRCS run_api_test.cpp DEPS umbra::scenario nlohmann_json::nlohmann_json umbra_test_support)
target_compile_definitions(run_api_test PRIVATE UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The run's tables (issue 28 item 18): --columns, --format netcdf read back through the netCDF C API.
umbra_add_test(NAME run_tables SRCS run_tables_test.cpp DEPS umbra::scenario PkgConfig::NETCDF nlohmann_json::nlohmann_json umbra_test_support)
# The cost model and the limits (issue 25): refusals by the functions that do the work, estimates
# against the real documents and files.
umbra_add_test(NAME cost SRCS cost_test.cpp DEPS umbra::scenario umbra::output nlohmann_json::nlohmann_json umbra_test_support)
target_compile_definitions(cost_test PRIVATE UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Usability (issue 13): what a new user trips over, through the command line in-process.
umbra_add_test(NAME cli_usability SRCS cli_usability_test.cpp DEPS umbra::tools)
target_compile_definitions(cli_usability_test PRIVATE UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# `umbra srp-table` (issue 29), in-process.
umbra_add_test(NAME cli_srp_table SRCS cli_srp_table_test.cpp DEPS umbra::tools umbra_test_support)
target_compile_definitions(cli_srp_table_test PRIVATE UMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" UMBRA_EXE="$<TARGET_FILE:umbra>")
add_dependencies(cli_srp_table_test umbra)
# The Python module (tools/python): pytest suites in tests/python, where the module is built and
# pytest is installed for its interpreter; `python_pip_install` installs the package into a fresh
# venv, offline, reusing this build. The tests marked `timing` (two threads against one) are a
# measurement, not a gate: CI's shared 2 cores cannot promise a free second core, so they are run
# by hand (`pytest tests/python -m timing`), and the GIL's release is asserted without a clock.
if(TARGET umbra_python)
  execute_process(COMMAND ${UMBRA_PYTHON} -c "import pytest, pandas" RESULT_VARIABLE umbra_no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(umbra_no_pytest)
    message(STATUS "Python tests: off (python3-pytest and python3-pandas are needed for ${UMBRA_PYTHON})")
  else()
    set(umbra_pytest ${UMBRA_PYTHON} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/python -q -p no:cacheprovider)
    set(umbra_pytest_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "UMBRA_EXE=$<TARGET_FILE:umbra>" "PYTHONDONTWRITEBYTECODE=1")
    add_test(NAME python COMMAND ${umbra_pytest} -m "not timing and not pip" WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    add_test(NAME python_pip_install COMMAND ${umbra_pytest} -m pip WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python PROPERTIES ENVIRONMENT "${umbra_pytest_env}")
    set_tests_properties(python PROPERTIES TIMEOUT 600 LABELS non-cpp COST 15)
    set_tests_properties(python_pip_install PROPERTIES TIMEOUT 1800 LABELS non-cpp COST 10
      ENVIRONMENT "${umbra_pytest_env};UMBRA_PIP_CMAKE_BUILD_DIR=${PROJECT_BINARY_DIR}")
  endif()
endif()

# `umbra serve` end to end (tests/serve, Python standard library + pytest): each test starts the
# build's umbra on 127.0.0.1:0 and reads the port back; the load test (2000 requests) and the
# kill -9 / SIGTERM tests are bounded and stop by themselves. Also run in the ASan build.
execute_process(COMMAND ${UMBRA_PYTHON} -c "import pytest" RESULT_VARIABLE umbra_serve_no_pytest OUTPUT_QUIET ERROR_QUIET)
if(umbra_serve_no_pytest)
  message(STATUS "serve tests: off (python3-pytest is needed for ${UMBRA_PYTHON})")
else()
  add_test(NAME serve COMMAND ${UMBRA_PYTHON} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/serve -q -p no:cacheprovider -s
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(serve PROPERTIES TIMEOUT 1500 COST 50
    ENVIRONMENT "UMBRA_BIN=$<TARGET_FILE:umbra>;UMBRA_SANITIZE=${UMBRA_SANITIZE};PYTHONDONTWRITEBYTECODE=1")
endif()
# The browser app (tools/web, issue 30) in Debian's headless Chromium, driven by playwright-core
# (tools/web's npm packages), against the build's `umbra serve` on 127.0.0.1:0: skipped (77) without
# Chromium, the packages or the built app.
find_program(UMBRA_TEST_NODE node)
if(NOT UMBRA_TEST_NODE)
  message(STATUS "web_app test: off (node is needed)")
else()
  add_test(NAME web_app COMMAND ${UMBRA_TEST_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/app_test.mjs $<TARGET_FILE:umbra>)
  set_tests_properties(web_app PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 PROCESSORS 2 LABELS non-cpp COST 25)
endif()
umbra_add_test(NAME contour_shadow SRCS contour_shadow_test.cpp DEPS umbra_projection_internal umbra::scenario umbra_test_support)
# The sanitizer suite has one ctest entry per program (cmake/umbra_helpers.cmake): the programs that
# take longest there start first, after serve, so that none of them runs alone at the end of -j2.
# Roughly their seconds under ASan on two idle cores; only their order matters.
if(UMBRA_SANITIZE STREQUAL "address")
  set_tests_properties(run_resume_test PROPERTIES COST 45)
  set_tests_properties(cli_usability_test PROPERTIES COST 30)
  set_tests_properties(power_test render_test cost_test PROPERTIES COST 20)
  set_tests_properties(cross_validation_test cli_test earth_run_test earth_radiation_test projection_test
                       contour_shadow_test run_api_test PROPERTIES COST 12)
endif()

# The documentation (tests/docs): every command and JSON snippet of README.md and docs/*.md is run
# or checked against the build's umbra, so the pages cannot drift from the program. The curl lines
# go to a server the test starts on 127.0.0.1:0; what cannot run here is listed in the test.
# Debian's interpreter, which the pages' `python3` means and the Python module is built for.
set(umbra_docs_python /usr/bin/python3)
execute_process(COMMAND ${umbra_docs_python} -c "import pytest" RESULT_VARIABLE umbra_docs_no_pytest OUTPUT_QUIET ERROR_QUIET)
if(umbra_docs_no_pytest)
  message(STATUS "docs test: off (python3-pytest is needed for ${umbra_docs_python})")
else()
  add_test(NAME docs COMMAND ${umbra_docs_python} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/docs -q -rs -p no:cacheprovider
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs PROPERTIES TIMEOUT 600 LABELS non-cpp COST 60
    ENVIRONMENT "UMBRA_BIN=$<TARGET_FILE:umbra>;UMBRA_BUILD_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()

# The installed package (issue 25): `cmake --install` into a scratch prefix in this build, then
# examples/cpp built against it with find_package(Umbra) and run (tests/install/consumer_test.cmake).
# Not in a sanitized or fuzzing build: its static libraries need a runtime the package does not
# hand to its users.
if(UMBRA_SANITIZE STREQUAL "none" AND NOT UMBRA_BUILD_FUZZ)
  add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_consumer -DCXX=${CMAKE_CXX_COMPILER}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.cmake)
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 LABELS install)
endif()
