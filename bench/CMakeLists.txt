# Google Benchmark programs. Everything compared sits in one binary (the solvers, the raw Embree
# baselines, the peers) so that their ratios are measured in one run on the same input. Run through
# bench/run_benchmarks.sh, which prints the table with the ratio columns; see BENCHMARKS.md.
add_executable(solver_bench
  solver_bench.cpp bench_scenes.cpp raytrace_bench.cpp projection_bench.cpp peer_bench.cpp run_bench.cpp
  faces_bench.cpp power_bench.cpp srp_bench.cpp earth_bench.cpp)
# The raw baselines call Embree directly, so the bench links it (the solver still hides it); the
# contour benchmarks time the projection's ContourShadow through its private headers.
target_link_libraries(solver_bench PRIVATE umbra::scenario umbra::flight umbra::raytrace umbra_projection_internal embree TBB::tbb
                                           benchmark::benchmark umbra_warnings)
# Its ten files parse the same Eigen, Google Benchmark and oneTBB headers: once (cmake/umbra_helpers.cmake).
umbra_library_pch(solver_bench <benchmark/benchmark.h> <tbb/global_control.h>)
# The SRP scenes are the tests' (tests/support/srp_scenes.hpp), so both time and test one spacecraft.
target_include_directories(solver_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# The projection solver is being finished in its own module; benchmark it as soon as its library
# builds it.
get_target_property(umbra_projection_sources umbra_projection SOURCES)
list(FILTER umbra_projection_sources INCLUDE REGEX "contour_projection_solver\\.cpp$")
if(umbra_projection_sources)
  target_compile_definitions(solver_bench PRIVATE UMBRA_BENCH_HAVE_PROJECTION_SOLVER=1)
else()
  message(STATUS "solver_bench: ContourProjectionSolver not built yet, its benchmarks are left out")
  target_compile_definitions(solver_bench PRIVATE UMBRA_BENCH_HAVE_PROJECTION_SOLVER=0)
endif()

# CGAL (libcgal-dev) is an optional peer: the bench builds without it. Header-only since CGAL 5.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  target_link_libraries(solver_bench PRIVATE CGAL::CGAL)
  target_compile_definitions(solver_bench PRIVATE UMBRA_BENCH_HAVE_CGAL=1)
  # CGAL's headers trip the project's pedantic warnings; they are not ours to fix.
  set_source_files_properties(peer_bench.cpp PROPERTIES COMPILE_OPTIONS "-Wno-shadow")
else()
  message(STATUS "solver_bench: CGAL not found (apt-get install libcgal-dev), its peer benchmark is left out")
  target_compile_definitions(solver_bench PRIVATE UMBRA_BENCH_HAVE_CGAL=0)
endif()

# The whole-run benchmarks read the example scenarios.
target_compile_definitions(solver_bench PRIVATE UMBRA_BENCH_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
