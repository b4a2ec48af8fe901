# The onboard stack and its scheduler: runs estimation, mapping, planning, control and the mission on
# the airframe seams of airframe.h. Never links the simulator, DDS or Civetweb (a real airframe
# drops in behind the same seams).
tunnelfly_module(onboard
  SOURCES
    cost_stats.cpp
    onboard_config.cpp
    onboard_stack.cpp
  PUBLIC_LIBS
    tunnelfly::common tunnelfly::control tunnelfly::estimation tunnelfly::mapping
    tunnelfly::planning tunnelfly::mission)
