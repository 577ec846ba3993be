# Clipper 6 (libpolyclipping) has no CMake config in Debian 12; its pkg-config file is correct.
# GLOBAL so the static library's private link item resolves in the directories that link it.
pkg_check_modules(POLYCLIPPING REQUIRED IMPORTED_TARGET GLOBAL polyclipping)

umbra_add_library(NAME projection
  SRCS src/contour_projection_solver.cpp src/contour_projection_occluders.cpp src/contour_projection_convex_cut.cpp
       src/contour_projection_faces.cpp src/contour_projection_earth.cpp src/shadow_region.cpp src/internal/contour_shadow.cpp
       src/internal/contour_walk.cpp src/internal/contour_loops.cpp src/internal/silhouette.cpp src/internal/clip.cpp
       src/internal/polygon_union.cpp src/internal/cell_coverage.cpp src/internal/receiver_plane.cpp
       src/internal/panel_frame.cpp
  DEPS umbra::model
  PRIVATE_DEPS PkgConfig::POLYCLIPPING)

# The module's private headers (src/internal/), for the tests and benchmarks that check its parts
# from inside the wall; no library links this.
add_library(umbra_projection_internal INTERFACE)
target_include_directories(umbra_projection_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(umbra_projection_internal INTERFACE umbra::projection)
