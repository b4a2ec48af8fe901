# Planning tests on analytic distance fields (straight / bent tubes, pipes, ducts) defined here.
tunnelfly_gtest(planning_center_line_test LABELS unit
  SOURCES analytic_tube.cpp analytic_tube_test.cpp center_line_test.cpp
    center_line_robustness_test.cpp
  LIBS tunnelfly::planning)
tunnelfly_gtest(planning_optimizer_test LABELS unit
  SOURCES bspline_optimizer_test.cpp final_trajectory_test.cpp
  LIBS tunnelfly::planning)
tunnelfly_gtest(planning_tunnel_planner_test LABELS unit
  SOURCES analytic_tube.cpp tunnel_planner_test.cpp speed_governor_test.cpp
  LIBS tunnelfly::planning)
