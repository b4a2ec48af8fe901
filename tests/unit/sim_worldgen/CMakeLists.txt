tunnelfly_gtest(sim_worldgen_test LABELS unit
  SOURCES
    world_generator_test.cpp
    reason_tally_test.cpp
  LIBS tunnelfly::sim_worldgen)
