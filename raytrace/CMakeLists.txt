# Embree stays behind this module's wall: linked PRIVATE, not included by public headers.
umbra_add_library(NAME raytrace
  SRCS src/embree_shadow_solver.cpp src/reflection_tracer.cpp src/internal/adaptive_trace.cpp src/internal/bounce_trace.cpp src/internal/embree_handles.cpp src/internal/face_trace.cpp
       src/internal/spacecraft_geometry.cpp src/internal/tile_kernel.cpp src/scene_renderer.cpp
  DEPS umbra::model
  PRIVATE_DEPS embree TBB::tbb)
# A cell's rays must be bit-identical whichever kernel builds them (full or adaptive mode, packet
# or single rays): forbid the compiler to fuse a multiply and an add in one place and not another.
target_compile_options(umbra_raytrace PRIVATE -ffp-contract=off)
