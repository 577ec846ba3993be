# umbra_output: the formats the front ends share, so the CLI and the service write the same bytes:
# the JSON of a snapshot and a comparison, shadow masks and renders through OpenImageIO, the run's
# curves and report. Its headers show nlohmann::json and the renderer's types, so those two are
# public dependencies; everything else stays private.
umbra_add_library(NAME output
  SRCS src/result_json.cpp src/mask_writer.cpp src/compare_json.cpp src/image_file.cpp src/overlay.cpp src/render.cpp
       src/report.cpp src/run_outputs.cpp
  DEPS umbra::scenario umbra::raytrace nlohmann_json::nlohmann_json
  PRIVATE_DEPS umbra::projection PkgConfig::OIIO TBB::tbb)
# The plot script (tools/plot/curves.py) is found relative to the running program, no path of this
# machine compiled in: <prefix>/bin/umbra runs <prefix>/share/umbra/curves.py once installed
# (cmake/umbra_install.cmake), and the build copies it to the same place relative to its programs
# (<build>/tools/umbra, <build>/tests/*: <build>/share/umbra/curves.py).
file(RELATIVE_PATH umbra_data_from_bin "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_PREFIX}/${UMBRA_INSTALL_DATA_DIR}")
target_compile_definitions(umbra_output PRIVATE UMBRA_DATA_FROM_BIN="${umbra_data_from_bin}")
get_filename_component(umbra_build_data_dir "${PROJECT_BINARY_DIR}/tools/${umbra_data_from_bin}" ABSOLUTE)
add_custom_command(OUTPUT "${umbra_build_data_dir}/curves.py"
  COMMAND ${CMAKE_COMMAND} -E copy_if_different "${PROJECT_SOURCE_DIR}/tools/plot/curves.py" "${umbra_build_data_dir}/curves.py"
  DEPENDS "${PROJECT_SOURCE_DIR}/tools/plot/curves.py"
  COMMENT "the plot script beside the build's programs")
add_custom_target(umbra_plot_script ALL DEPENDS "${umbra_build_data_dir}/curves.py")
add_dependencies(umbra_output umbra_plot_script)
