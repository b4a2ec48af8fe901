find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

# The app library: wires the simulated airframe (today's driver) to the onboard modules.
tunnelfly_module(app
  SOURCES
    flight_log.cpp
    flight_metrics.cpp
    ground_bridge.cpp
    linked_mission.cpp
    mission_flight.cpp
    reference_flight.cpp
    reference_trajectory.cpp
    simulated_camera.cpp
    simulated_vehicle.cpp
    summary.cpp
    truth_pose_estimator.cpp
    vehicle_config.cpp
  PUBLIC_LIBS
    tunnelfly::common tunnelfly::control tunnelfly::sim_world tunnelfly::sim_physics
    tunnelfly::sim_flight_controller tunnelfly::sim_sensors tunnelfly::sim_faults tunnelfly::mapping tunnelfly::estimation
    tunnelfly::planning tunnelfly::mission tunnelfly::onboard tunnelfly::transport
  PRIVATE_LIBS nlohmann_json::nlohmann_json)

add_executable(tunnelfly-vehicle main.cpp)
target_link_libraries(tunnelfly-vehicle PRIVATE tunnelfly::app CLI11::CLI11)

# The speed-selection experiment tool (paper Sec. III-C.2): sweeps speeds x seeds.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/CMakeLists.txt)
  add_subdirectory(sweep)
endif()
