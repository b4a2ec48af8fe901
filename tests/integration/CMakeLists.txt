# Multi-process tests over real DDS on localhost (deploy/cyclonedds/loopback.xml), label
# "integration":
#   vehicle_ground_integration  the REAL tunnelfly-vehicle + tunnelfly-ground, the test client
#                               playing the browser (operator flight, ground restart, bad commands)
#   ground_station_integration  ground-only behaviour against fake_vehicle_fixture (TEST FIXTURE:
#                               scripted vehicle on the real VehicleLink)
#   web_server_attack_integration  the real WebServer (Civetweb, loopback) attacked with raw
#                               sockets: slow reader, idle/half-sent connections, methods, frames
find_package(civetweb CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(octomap REQUIRED CONFIG)

# Harness shared by the integration tests (and the ground bench): child processes, a WebSocket
# client that plays the browser, isolated domains, ground and vehicle launchers.
add_library(tunnelfly_test_harness STATIC
  process_harness.cpp ws_test_client.cpp ground_test_support.cpp raw_socket.cpp)
target_include_directories(tunnelfly_test_harness PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tunnelfly_test_harness
  PUBLIC nlohmann_json::nlohmann_json civetweb::civetweb tunnelfly::ground)

add_executable(fake_vehicle_fixture fake_vehicle_fixture.cpp)
target_include_directories(fake_vehicle_fixture PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(fake_vehicle_fixture PRIVATE
  tunnelfly::transport tunnelfly::map_codec ${OCTOMAP_LIBRARIES} CLI11::CLI11)

set(tunnelfly_loopback_dds "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")

tunnelfly_gtest(ground_station_integration LABELS integration TIMEOUT 180
  SOURCES ground_station_test.cpp
  LIBS tunnelfly_test_harness
  ENV "${tunnelfly_loopback_dds}")
add_dependencies(ground_station_integration fake_vehicle_fixture tunnelfly-ground)

# No DDS: each test starts its own WebServer; wall time is network timeouts (~60 s in all).
tunnelfly_gtest(web_server_attack_integration LABELS integration TIMEOUT 180
  SOURCES web_server_attack_test.cpp
  LIBS tunnelfly_test_harness)

# Three real flights of ~15 s simulated each (paced to the wall clock; ~40 s each on a loaded
# 2-core machine).
if(TARGET tunnelfly-vehicle)
  tunnelfly_gtest(vehicle_ground_integration LABELS integration TIMEOUT 480
    SOURCES vehicle_ground_test.cpp
    LIBS tunnelfly_test_harness
    ENV "${tunnelfly_loopback_dds}")
  add_dependencies(vehicle_ground_integration tunnelfly-vehicle tunnelfly-ground)
endif()

# DDS Security against a third process (test ATTACKER dds_intruder, no security / observer
# identity / rogue CA) with the real vehicle and ground on the secure profile.
add_executable(dds_intruder dds_intruder.cpp)
target_link_libraries(dds_intruder PRIVATE tunnelfly::messages CLI11::CLI11)
if(TARGET tunnelfly-vehicle)
  tunnelfly_gtest(dds_security_integration LABELS integration TIMEOUT 300
    SOURCES dds_security_test.cpp
    LIBS tunnelfly_test_harness
    ENV "${tunnelfly_loopback_dds}")
  add_dependencies(dds_security_integration tunnelfly-vehicle tunnelfly-ground dds_intruder)
endif()
