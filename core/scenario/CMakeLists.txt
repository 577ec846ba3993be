# umbra::scenario: the scenario file and its readers, the time loop and the run API that every front
# end (CLI, service, Python) calls. JSON, Assimp and oneTBB stay private.
umbra_add_library(NAME scenario
  SRCS src/scenario.cpp src/default_scenario.cpp src/json_reader.cpp src/electrical_reader.cpp src/panel_fit.cpp
       src/mesh_import.cpp src/simulation.cpp
  DEPS umbra::flight
  PRIVATE_DEPS nlohmann_json::nlohmann_json assimp::assimp TBB::tbb)
