# umbra_output: the formats the front ends share, so the CLI and the service write the same bytes:
# the JSON of a snapshot and a comparison, shadow masks and renders through OpenImageIO, the run's
# curves and report. Its headers show nlohmann::json and the renderer's types, so those two are
# public dependencies; everything else stays private.
umbra_add_library(NAME output
  SRCS src/result_json.cpp src/mask_writer.cpp src/compare_json.cpp src/image_file.cpp src/overlay.cpp src/render.cpp
       src/report.cpp src/run_outputs.cpp
  DEPS umbra::scenario umbra::raytrace nlohmann_json::nlohmann_json
  PRIVATE_DEPS umbra::projection PkgConfig::OIIO TBB::tbb)
target_compile_definitions(umbra_output PRIVATE UMBRA_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/curves.py")
