# Ground-station benchmarks (built, never run by ctest). bench_ground_link flies the real vehicle
# with the integration harness; bench_map_frames is Google Benchmark.
if(TARGET tunnelfly_test_harness AND TARGET tunnelfly-vehicle)
  add_executable(bench_ground_link bench_ground_link.cpp)
  target_link_libraries(bench_ground_link PRIVATE tunnelfly_test_harness)
  add_dependencies(bench_ground_link tunnelfly-vehicle tunnelfly-ground)
endif()
if(TARGET benchmark::benchmark)
  find_package(octomap REQUIRED CONFIG)
  add_executable(bench_map_frames bench_map_frames.cpp)
  target_include_directories(bench_map_frames PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(bench_map_frames PRIVATE tunnelfly::ground tunnelfly::map_codec
    ${OCTOMAP_LIBRARIES} benchmark::benchmark)
endif()
