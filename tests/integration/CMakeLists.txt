# Multi-process tests over real DDS on localhost (deploy/cyclonedds/loopback.xml), label
# "integration". fake_vehicle_fixture is a TEST FIXTURE (scripted vehicle on the real adapter);
# the lead will add tests against the real tunnelfly-vehicle here.
find_package(civetweb CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(octomap REQUIRED CONFIG)

# Harness shared by the integration tests (and the ground bench): child processes, a WebSocket
# client that plays the browser.
add_library(tunnelfly_test_harness STATIC process_harness.cpp ws_test_client.cpp)
target_include_directories(tunnelfly_test_harness PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tunnelfly_test_harness
  PUBLIC nlohmann_json::nlohmann_json civetweb::civetweb tunnelfly::ground)

add_executable(fake_vehicle_fixture fake_vehicle_fixture.cpp)
target_include_directories(fake_vehicle_fixture PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(fake_vehicle_fixture PRIVATE
  tunnelfly::transport tunnelfly::map_codec ${OCTOMAP_LIBRARIES} CLI11::CLI11)

tunnelfly_gtest(ground_station_integration LABELS integration TIMEOUT 240
  SOURCES ground_station_test.cpp
  LIBS tunnelfly_test_harness
  ENV "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
add_dependencies(ground_station_integration fake_vehicle_fixture tunnelfly-ground)
