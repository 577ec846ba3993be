# core/ holds three libraries, lowest first; each may use only the ones above it in this list.
#   model    geometry, meshes, spacecraft and panels, illumination results, the solver contract
#   flight   time, Sun, orbits, ephemerides, eclipse, attitude, steering, power
#   scenario the scenario file and its readers, the time loop and the run API
add_subdirectory(model)
add_subdirectory(flight)
add_subdirectory(scenario)
