# The world generator: random, validated tunnel worlds for robustness sweeps, and the
# tunnelfly-worldgen tool that writes them as world files.
find_package(CLI11 REQUIRED)

tunnelfly_module(sim_worldgen
  SOURCES
    reason_tally.cpp
    world_generator.cpp
    world_writer.cpp
    generation_report.cpp
  PUBLIC_LIBS tunnelfly::sim_world)

add_executable(tunnelfly-worldgen main.cpp)
target_link_libraries(tunnelfly-worldgen PRIVATE tunnelfly::sim_worldgen CLI11::CLI11)
