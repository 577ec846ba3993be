# umbra::flight: where the spacecraft is, where the Sun is, how the spacecraft and its panels point,
# and what the panels deliver. ERFA (time scales, ephemerides) and oneTBB (the power model's
# search) stay private.
umbra_add_library(NAME flight
  SRCS src/time.cpp src/sun.cpp src/orbit.cpp src/eclipse.cpp src/attitude.cpp src/power.cpp src/single_diode.cpp
       src/string_curves.cpp src/solar_cell_grid.cpp src/ccsds_kvn.cpp src/oem.cpp src/aem.cpp src/tle.cpp src/sgp4.cpp
       src/earth_surface.cpp src/earth_radiation.cpp src/thermal.cpp src/power_budget.cpp
  DEPS umbra::model
  PRIVATE_DEPS PkgConfig::ERFA TBB::tbb)
