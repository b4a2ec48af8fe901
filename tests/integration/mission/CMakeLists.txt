# The autonomous mission closed loop: simulated sensors -> mapping -> planning -> mission -> control
# -> physics, in every catalogue tunnel (seeds 1-3), in 12 generated tunnels nobody tuned on, and in
# user-made world files. Shards so `ctest -j2` flies two missions at a time (each mission also runs
# its mapping worker thread). The shard filters together cover every test of the binary: a test
# that none names fails mission_flight_test_coverage.
tunnelfly_gtest(mission_flight_test LABELS integration TIMEOUT 1800
  SOURCES mission_flight_test.cpp
  LIBS tunnelfly::app tunnelfly::sim_worldgen
  SHARDS
    straight_curved1 "Tunnels/CatalogueMission.*/straight_*:Tunnels/CatalogueMission.*/curved_1_*"
    curved2_curved3 "Tunnels/CatalogueMission.*/curved_2_*:Tunnels/CatalogueMission.*/curved_3_*"
    vents "Tunnels/CatalogueMission.*/vent_*"
    unseen_a "Unseen/*/gen_0:Unseen/*/gen_1:Unseen/*/gen_2:Unseen/*/gen_3:Unseen/*/gen_4:Unseen/*/gen_5"
    unseen_b "Unseen/*/gen_6:Unseen/*/gen_7:Unseen/*/gen_8:Unseen/*/gen_9:Unseen/*/gen_10:Unseen/*/gen_11"
    speeds_user "Mission.StraightTunnelAtOtherSpeeds:Mission.UserMadeWorldFiles"
    two_mps "Mission.StraightTunnelAtTwoMetresPerSecond"
    determinism "Mission.SameSeedSameFlight:Mission.MappingThreadOrInlineSameFlight")
target_compile_definitions(mission_flight_test PRIVATE
  TUNNELFLY_MISSION_WORLDS="${CMAKE_CURRENT_SOURCE_DIR}/worlds")

# Simulated hardware faults in the curved_2 bend (vehicle/sim/faults): each ends in a defined safe
# behaviour (docs/security.md, "Faults injected"). Six missions of ~25 s simulated each.
tunnelfly_gtest(mission_fault_test LABELS integration TIMEOUT 1800
  SOURCES mission_fault_test.cpp
  LIBS tunnelfly::app)
# The mission on the visual-inertial odometry (deploy/params/vio.yaml), faults included.
tunnelfly_gtest(mission_vio_test LABELS integration TIMEOUT 1800
  SOURCES mission_vio_test.cpp
  LIBS tunnelfly::app)
target_compile_definitions(mission_vio_test PRIVATE
  TUNNELFLY_PLAIN_SECTION_WORLD="${PROJECT_SOURCE_DIR}/tests/unit/sim_world/worlds/plain_section.yaml")
