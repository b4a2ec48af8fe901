if(TARGET benchmark::benchmark AND TARGET tunnelfly::sim_world)
  add_executable(sim_sensors_bench sim_sensors_bench.cpp)
  target_link_libraries(sim_sensors_bench PRIVATE tunnelfly::sim_sensors benchmark::benchmark)
endif()
