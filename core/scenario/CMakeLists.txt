# umbra::scenario: the scenario file and its readers, the time loop and the run API that every front
# end (CLI, service, Python) calls. It is the one target that knows both solvers (solver_factory);
# JSON, Assimp, oneTBB and the solvers' own dependencies stay private.
umbra_add_library(NAME scenario
  SRCS src/scenario.cpp src/default_scenario.cpp src/json_reader.cpp src/file_source.cpp src/base64.cpp
       src/timing_reader.cpp src/body_reader.cpp src/optical_reader.cpp src/panel_reader.cpp src/electrical_reader.cpp
       src/orbit_reader.cpp src/attitude_reader.cpp src/solver_reader.cpp src/panel_placement.cpp src/panel_fit.cpp
       src/mesh_import.cpp src/simulation.cpp src/panel_power.cpp src/solver_factory.cpp src/compare.cpp src/run_summary.cpp
       src/series_row.cpp src/scenario_inputs.cpp src/run_files.cpp src/run.cpp src/constellation.cpp src/spacecraft_srp.cpp
       src/cost.cpp src/srp_table.cpp src/srp_table_files.cpp src/orbit_summary.cpp src/earth_radiation_reader.cpp
       src/thermal_reader.cpp src/power_system_reader.cpp src/carried_state.cpp src/budget_stats.cpp src/daily_stats.cpp
       src/table_output.cpp src/netcdf_table.cpp
  DEPS umbra::flight
  PRIVATE_DEPS umbra::raytrace umbra::projection nlohmann_json::nlohmann_json assimp::assimp TBB::tbb PkgConfig::NETCDF)
