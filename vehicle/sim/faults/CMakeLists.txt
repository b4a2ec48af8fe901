# Hardware fault injection on simulated time (camera blackout, depth-noise burst, IMU spike,
# stalled mapping worker): what real drivers and threads do when they misbehave. Default off.
tunnelfly_module(sim_faults
  SOURCES fault_schedule.cpp
  PUBLIC_LIBS tunnelfly::common)
