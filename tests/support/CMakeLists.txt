# Fakes at the tests' own edges, shared by several suites: analytic distance fields of tunnels.
tunnelfly_module(test_fields
  SOURCES analytic_tube.cpp
  PUBLIC_LIBS tunnelfly::common)

# The Ceres B-spline optimiser the planner replaced: a baseline for replan_bench and a cross-check
# of the planner's own solver. Never linked into the product.
find_package(Ceres 2.1 REQUIRED CONFIG)
tunnelfly_module(ceres_bspline_baseline
  SOURCES ceres_bspline_baseline.cpp
  PUBLIC_LIBS tunnelfly::planning
  PRIVATE_LIBS Ceres::ceres)
