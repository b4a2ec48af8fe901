# Planner timing on analytic tunnels: prints p50/p99 per stage (centre line, optimisation,
# mini-jerk, total). Built with the benches, never run by ctest.
add_executable(planning_bench planning_bench.cpp)
target_link_libraries(planning_bench PRIVATE tunnelfly::planning tunnelfly::test_fields)

# The planner on the real onboard map (simulated depth camera -> OctoMap -> local EDF) of every
# catalogue world, without flying: plan status, centre-line stop reasons, axis error, timing.
add_executable(planning_real_map_bench real_map_bench.cpp)
target_link_libraries(planning_real_map_bench PRIVATE tunnelfly::app)
