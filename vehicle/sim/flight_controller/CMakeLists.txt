# The simulated flight controller (inner attitude/rate loops + mixer). Part of the simulator: only
# the app and closed-loop tests link it, never the onboard libraries.
if(NOT TARGET tunnelfly::sim_physics)
  message(STATUS "sim/flight_controller: tunnelfly::sim_physics not defined yet, skipping")
  return()
endif()
tunnelfly_module(sim_flight_controller
  SOURCES
    mixer.cpp
    sim_flight_controller.cpp
  PUBLIC_LIBS tunnelfly::common tunnelfly::sim_physics)
