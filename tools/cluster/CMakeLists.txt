# umbra::cluster: `umbra run` over the ranks of an MPI job (issue 17). With MPI (Open MPI from
# Debian) the run is split into (spacecraft, step block) units solved on every rank and merged on
# rank 0 into the files one process writes; without it the same API runs in this process alone, so
# the CLI calls one function either way. MPI stays private: no header of ours names it.
find_package(MPI QUIET COMPONENTS CXX)
option(UMBRA_MPI "Distribute umbra run over MPI ranks (needs Open MPI: openmpi-bin, libopenmpi-dev)" ${MPI_CXX_FOUND})
if(UMBRA_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  umbra_add_library(NAME cluster SRCS src/partition.cpp src/mpi_run.cpp
    DEPS umbra::scenario
    PRIVATE_DEPS MPI::MPI_CXX)
  message(STATUS "MPI: on (${MPI_CXX_LIBRARY_VERSION_STRING})")
else()
  umbra_add_library(NAME cluster SRCS src/partition.cpp src/single_run.cpp DEPS umbra::scenario)
  message(STATUS "MPI: off (install openmpi-bin and libopenmpi-dev, or -DUMBRA_MPI=ON)")
endif()
