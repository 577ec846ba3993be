# The version header, and what `cmake --install build --prefix P` puts under P:
#   lib/            the engine's static libraries: model, flight, scenario, raytrace, projection
#   include/umbra/  their public headers (each library's include/ folder whole) and version.hpp
#   lib/cmake/Umbra UmbraConfig.cmake, its version file and the targets Umbra::<library>, for
#                   find_package(Umbra) (examples/cpp)
#   bin/umbra       the program, and share/umbra/curves.py, the plot script it runs
# The front ends' libraries (output, serve, cluster, tools) are parts of the program, not an API.
include(CMakePackageConfigHelpers)

# One version: project(umbra VERSION ...) -> umbra/version.hpp, seen through umbra::model by every
# target of ours (the CLI's --version, the Python module's __version__).
set(umbra_generated_include "${PROJECT_BINARY_DIR}/generated/include")
configure_file("${CMAKE_CURRENT_LIST_DIR}/version.hpp.in" "${umbra_generated_include}/umbra/version.hpp" @ONLY)
target_include_directories(umbra_model PUBLIC $<BUILD_INTERFACE:${umbra_generated_include}>)
install(FILES "${umbra_generated_include}/umbra/version.hpp" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/umbra)

set(umbra_packaged model flight scenario raytrace projection)
set(umbra_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/Umbra)
foreach(name IN LISTS umbra_packaged)
  set_target_properties(umbra_${name} PROPERTIES EXPORT_NAME ${name})
  get_target_property(umbra_library_dir umbra_${name} SOURCE_DIR)
  # The include/ folder whole: what a library makes public is what is installed, and a header it
  # moves to src/ leaves the install with it.
  install(DIRECTORY "${umbra_library_dir}/include/" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS umbra_${name} EXPORT UmbraTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endforeach()
install(EXPORT UmbraTargets NAMESPACE Umbra:: DESTINATION ${umbra_package_dir})
configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/UmbraConfig.cmake.in" "${PROJECT_BINARY_DIR}/UmbraConfig.cmake"
                              INSTALL_DESTINATION ${umbra_package_dir})
# 0.x: a new minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/UmbraConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/UmbraConfig.cmake" "${PROJECT_BINARY_DIR}/UmbraConfigVersion.cmake"
        DESTINATION ${umbra_package_dir})

# The program and the plot script `umbra run` finds beside it (tools/output/CMakeLists.txt).
install(TARGETS umbra RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES "${PROJECT_SOURCE_DIR}/tools/plot/curves.py" DESTINATION ${UMBRA_INSTALL_DATA_DIR})
