# Feature tracking on the simulator's rendered grey frames flown along the straight tunnel (label
# "integration"): the paper's "minimum number of features tracked by the VIO system" vs speed.
# Added to the build by tests/CMakeLists.txt (integration/features).
if(TARGET tunnelfly::sim_sensors AND TARGET tunnelfly::sim_world AND TARGET tunnelfly::estimation)
  tunnelfly_gtest(estimation_features_sim_test LABELS integration TIMEOUT 600
    SOURCES features_sim_test.cpp
    LIBS tunnelfly::estimation tunnelfly::sim_sensors tunnelfly::sim_world)
endif()
