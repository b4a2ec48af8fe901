# libFuzzer targets (docs/security.md, section 4): the world YAML loader, the parameter YAML loader, the strict
# command-line number parser, the vehicle's command handler, and (CMakeLists_ground.cmake) the ground's WebSocket bytes and the
# map decoder. Built only with -DTUNNELFLY_FUZZ=ON (clang; the top-level CMakeLists.txt instruments
# every target with ASan + UBSan and fuzzer coverage); never in ctest. deploy/run-fuzz.sh builds
# them into build-fuzz and runs each for a bounded time over the seeds in corpus/.
add_executable(fuzz_world_yaml world_yaml_fuzz.cpp)
target_link_libraries(fuzz_world_yaml PRIVATE tunnelfly::sim_world)
target_link_options(fuzz_world_yaml PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_param_yaml param_yaml_fuzz.cpp)
target_link_libraries(fuzz_param_yaml PRIVATE tunnelfly::common)
target_link_options(fuzz_param_yaml PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_cli_number cli_number_fuzz.cpp)
target_link_libraries(fuzz_cli_number PRIVATE tunnelfly::common)
target_link_options(fuzz_cli_number PRIVATE -fsanitize=fuzzer)

# The vehicle's command handler: pairing and kind checks, then Mission::handle on the mission
# test rig (a real planner and trajectory server on an analytic tunnel).
add_executable(fuzz_vehicle_commands fuzz_vehicle_commands.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/analytic_tube.cpp
  ${PROJECT_SOURCE_DIR}/vehicle/transport/ground_pairing.cpp)
target_include_directories(fuzz_vehicle_commands PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_vehicle_commands PRIVATE tunnelfly::mission)
target_link_options(fuzz_vehicle_commands PRIVATE -fsanitize=fuzzer)

# The ground's targets: the WebSocket bytes (frame reader, session, command parser), the map decoder.
include(${CMAKE_CURRENT_LIST_DIR}/CMakeLists_ground.cmake)
