# One version: project(umbra VERSION ...) -> umbra/version.hpp, seen through umbra::model by every
# target of ours (the CLI's --version, the Python module's __version__).
set(umbra_generated_include "${PROJECT_BINARY_DIR}/generated/include")
configure_file("${CMAKE_CURRENT_LIST_DIR}/version.hpp.in" "${umbra_generated_include}/umbra/version.hpp" @ONLY)
target_include_directories(umbra_model PUBLIC $<BUILD_INTERFACE:${umbra_generated_include}>)
