# Planning tests on analytic distance fields (straight / bent tubes, pipes, ducts; tests/support).
tunnelfly_gtest(planning_center_line_test LABELS unit
  SOURCES analytic_tube_test.cpp center_line_test.cpp center_line_robustness_test.cpp
  LIBS tunnelfly::planning tunnelfly::test_fields)
tunnelfly_gtest(planning_optimizer_test LABELS unit
  SOURCES bspline_optimizer_test.cpp final_trajectory_test.cpp
  LIBS tunnelfly::planning tunnelfly::ceres_bspline_baseline)
tunnelfly_gtest(planning_tunnel_planner_test LABELS unit
  SOURCES tunnel_planner_test.cpp speed_governor_test.cpp
  LIBS tunnelfly::planning tunnelfly::test_fields)
