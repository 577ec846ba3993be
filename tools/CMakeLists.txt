# umbra_tools: the command line and its output writers (JSON, images via OpenImageIO). The program
# itself (umbra.cpp) only forwards argv, so the CLI is testable in-process.
umbra_add_library(NAME tools
  SRCS src/cli.cpp src/solver_factory.cpp src/result_json.cpp src/mask_writer.cpp src/run_outputs.cpp src/compare.cpp
       src/render_command.cpp src/report.cpp
  DEPS umbra::scenario
  PRIVATE_DEPS umbra::raytrace umbra::projection CLI11::CLI11 nlohmann_json::nlohmann_json
               PkgConfig::OIIO TBB::tbb)

add_executable(umbra umbra.cpp)
target_link_libraries(umbra PRIVATE umbra::tools umbra_warnings)
target_compile_definitions(umbra_tools PRIVATE UMBRA_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/curves.py")
