# High-level control: SE(3) tracking and the trajectory server. Never links the simulator.
tunnelfly_module(control
  SOURCES
    se3_controller.cpp
    trajectory_server.cpp
  PUBLIC_LIBS tunnelfly::common)
