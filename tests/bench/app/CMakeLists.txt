# Whole-flight benchmarks: real-time factor of the reference flight (physics + control) and of the
# autonomous mission (all onboard modules + sensor simulation), with where the time goes.
add_executable(flight_bench flight_bench.cpp)
target_link_libraries(flight_bench PRIVATE tunnelfly::app)

# Replanning cost on recorded maps: the real Mapper fed by the simulated camera along the reference
# line, then the whole planner (centre line + optimisation + mini-jerk) timed on the map at several
# places in each tunnel.
if(TARGET tunnelfly_perception_flight)
  add_executable(replan_bench replan_bench.cpp)
  target_link_libraries(replan_bench PRIVATE tunnelfly_perception_flight
                                             tunnelfly::ceres_bspline_baseline)
endif()
