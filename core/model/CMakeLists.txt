# umbra::model: what a spacecraft is and what lights it. Eigen only, so the solvers that build on
# it (raytrace, projection) link nothing else of ours.
umbra_add_library(NAME model
  SRCS src/geometry.cpp src/shown_size.cpp src/error.cpp src/mesh.cpp src/spacecraft.cpp src/illumination.cpp src/sun_disk.cpp
       src/text_file.cpp src/output_file.cpp src/receiver.cpp src/srp.cpp src/earth_radiation_pressure.cpp
       src/radiation_source.cpp
  DEPS Eigen3::Eigen)
