# The tunnel mission state machine (paper Sec. III-A): pre-tunnel localisation and approach,
# intra-tunnel 10 Hz replanning, post-tunnel deceleration. Never links the simulator, DDS, Civetweb
# or OpenCV: it speaks to the planner, the trajectory server and the DistanceField interface.
tunnelfly_module(mission
  SOURCES
    maneuvers.cpp
    mission.cpp
    mission_commands.cpp
    mission_config.cpp
    mission_recovery.cpp
    mission_tunnel.cpp
    mission_watchdog.cpp
  PUBLIC_LIBS tunnelfly::common tunnelfly::planning tunnelfly::control)
