tunnelfly_gtest(control_test LABELS unit
  SOURCES se3_controller_test.cpp trajectory_server_test.cpp
  LIBS tunnelfly::control)

# The simulated flight controller and the closed loop need the physics; skipped until it exists.
if(TARGET tunnelfly::sim_flight_controller)
  tunnelfly_gtest(sim_flight_controller_test LABELS unit
    SOURCES mixer_test.cpp
    LIBS tunnelfly::sim_flight_controller)
  tunnelfly_gtest(control_closed_loop_test LABELS integration
    SOURCES closed_loop_test.cpp
    LIBS tunnelfly::control tunnelfly::sim_flight_controller
    TIMEOUT 600)
endif()
