# Entrance localisation on the simulator's rendered frames (label "integration"): the Embree RGB-D
# camera at each tunnel world's start pose, true pose as the estimated pose. Added to the build by
# tests/CMakeLists.txt (integration/entrance).
if(TARGET tunnelfly::sim_sensors AND TARGET tunnelfly::sim_world AND TARGET tunnelfly::estimation)
  tunnelfly_gtest(estimation_entrance_sim_test LABELS integration TIMEOUT 300
    SOURCES entrance_sim_test.cpp
    LIBS tunnelfly::estimation tunnelfly::sim_sensors tunnelfly::sim_world)
endif()
