# Physics benchmarks, built but never run by ctest:
#   build/tests/bench/sim_physics/sim_physics_bench        RK4 step cost (steps/s), aero on
#   build/tests/bench/sim_physics/sim_physics_tunnel_calib lateral RMS vs speed in the straight
#     tunnel under a simple reference controller (calibration figures for the disturbance model)
if(TARGET benchmark::benchmark)
  add_executable(sim_physics_bench physics_step_bench.cpp)
  target_link_libraries(sim_physics_bench PRIVATE tunnelfly::sim_physics benchmark::benchmark)
endif()
add_executable(sim_physics_tunnel_calib tunnel_calibration.cpp)
target_link_libraries(sim_physics_tunnel_calib PRIVATE tunnelfly::sim_physics)
