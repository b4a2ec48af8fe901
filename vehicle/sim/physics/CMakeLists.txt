# Simulated quadrotor: rigid body, motors, confined-space aerodynamics, contacts, IMU.
tunnelfly_module(sim_physics
  SOURCES
    quadrotor_params.cpp
    turbulence.cpp
    aero.cpp
    contact.cpp
    quadrotor_sim.cpp
    imu.cpp
  PUBLIC_LIBS tunnelfly::common tunnelfly::sim_world)
