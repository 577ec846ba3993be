# umbra_tools: the command line and its output formats (JSON, images via OpenImageIO), a thin client
# of the run API in umbra::scenario. The program itself (umbra.cpp) only forwards argv, so the CLI
# is testable in-process. Its headers show nlohmann::json and the renderer's types, so those two are
# public dependencies; everything else stays private.
umbra_add_library(NAME tools
  SRCS src/cli.cpp src/result_json.cpp src/mask_writer.cpp src/compare_json.cpp src/render_command.cpp src/report.cpp
  DEPS umbra::scenario umbra::raytrace nlohmann_json::nlohmann_json
  PRIVATE_DEPS umbra::projection CLI11::CLI11 PkgConfig::OIIO TBB::tbb)

add_executable(umbra umbra.cpp)
target_link_libraries(umbra PRIVATE umbra::tools umbra_warnings)
target_compile_definitions(umbra_tools PRIVATE UMBRA_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/curves.py"
                                           UMBRA_VERSION="${PROJECT_VERSION}")

# The Python module (`import umbra`), when pybind11 is there: tools/python.
add_subdirectory(python)
