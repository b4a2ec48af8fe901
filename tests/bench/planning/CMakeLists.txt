# Planner timing on analytic tunnels: prints p50/p99 per stage (centre line, optimisation,
# mini-jerk, total). Built with the benches, never run by ctest.
add_executable(planning_bench planning_bench.cpp ${PROJECT_SOURCE_DIR}/tests/unit/planning/analytic_tube.cpp)
target_link_libraries(planning_bench PRIVATE tunnelfly::planning)
