# The front ends, each a thin client of the run API in umbra::scenario:
#   output/  the formats they share (JSON, images, curves, report);
#   tools/   umbra_tools, the command line; the program itself (umbra.cpp) only forwards argv, so
#            the CLI is testable in-process;
#   serve/   `umbra serve`, the HTTP service;
#   cluster/ `umbra run` over the ranks of an MPI job;
#   python/  the Python module;
#   web/     the browser app `umbra serve` serves at /app/ (JavaScript, built with npm when found).
add_subdirectory(output)
add_subdirectory(serve)
add_subdirectory(cluster)
add_subdirectory(web)

umbra_add_library(NAME tools
  SRCS src/cli.cpp src/cli_common.cpp src/snapshot_command.cpp src/run_command.cpp src/plot_command.cpp src/compare_command.cpp
       src/render_command.cpp src/scenario_command.cpp src/serve_command.cpp src/srp_table_command.cpp
  DEPS umbra::scenario umbra::output
  PRIVATE_DEPS umbra::serve umbra::cluster CLI11::CLI11 PkgConfig::OIIO TBB::tbb)

add_executable(umbra umbra.cpp)
target_link_libraries(umbra PRIVATE umbra::tools umbra_warnings)

# The Python module (`import umbra`), when pybind11 is there: tools/python.
add_subdirectory(python)
