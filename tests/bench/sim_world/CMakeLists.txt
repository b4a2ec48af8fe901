# Per-call cost of the world queries the physics step makes (~4-8 per 1 ms step).
if(TARGET benchmark::benchmark)
  add_executable(sim_world_bench world_bench.cpp)
  target_link_libraries(sim_world_bench PRIVATE tunnelfly::sim_world benchmark::benchmark)
endif()
