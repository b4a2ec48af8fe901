tunnelfly_gtest(sim_physics_test LABELS unit
  SOURCES
    quadrotor_params_test.cpp
    quadrotor_sim_test.cpp
    aero_test.cpp
    turbulence_test.cpp
    contact_test.cpp
    imu_test.cpp
  LIBS tunnelfly::sim_physics)
