# Clipper 6 (libpolyclipping) has no CMake config in Debian 12; its pkg-config file is correct.
# GLOBAL so the static library's private link item resolves in the directories that link it.
pkg_check_modules(POLYCLIPPING REQUIRED IMPORTED_TARGET GLOBAL polyclipping)

umbra_add_library(NAME projection
  SRCS src/contour_projection_solver.cpp src/contour_shadow.cpp src/silhouette.cpp src/clip.cpp src/polygon_union.cpp
       src/cell_coverage.cpp src/shadow_region.cpp src/receiver_plane.cpp src/panel_frame.cpp
  DEPS umbra::model
  PRIVATE_DEPS PkgConfig::POLYCLIPPING)
