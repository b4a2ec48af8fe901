# Intra-tunnel planning: centre line (Algorithm 1), B-spline optimisation (banded LM), mini-jerk.
# Depends on common and on the header-only mapping::DistanceField interface, never on the mapping
# library, the simulator, DDS or Civetweb.

tunnelfly_module(planning
  SOURCES
    center_line.cpp
    center_line_geometry.cpp
    center_line_walk.cpp
    bspline_cost_terms.cpp
    bspline_optimizer.cpp
    banded_normal_equations.cpp
    final_trajectory.cpp
    speed_governor.cpp
    time_allocation.cpp
    tunnel_planner.cpp
  PUBLIC_LIBS tunnelfly::common)
