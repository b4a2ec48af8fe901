# The autonomous mission closed loop (issue 4): simulated sensors -> mapping -> planning -> mission ->
# control -> physics, in every catalogue tunnel and in user-made world files.
# Five shards so `ctest -j2` flies two missions at a time (each mission also runs its mapping
# worker thread); the catalogue matrix is 6 worlds x seeds 1-5.
tunnelfly_gtest(mission_flight_test LABELS integration TIMEOUT 1800
  SOURCES mission_flight_test.cpp
  LIBS tunnelfly::app
  SHARDS
    straight_curved1 "Tunnels/CatalogueMission.*/straight_*:Tunnels/CatalogueMission.*/curved_1_*"
    curved2_curved3 "Tunnels/CatalogueMission.*/curved_2_*:Tunnels/CatalogueMission.*/curved_3_*"
    vents "Tunnels/CatalogueMission.*/vent_*"
    speeds_user "Mission.StraightTunnelAtOtherSpeeds:Mission.UserMadeWorldFiles"
    determinism "Mission.SameSeedSameFlight:Mission.MappingThreadOrInlineSameFlight"
    # Anything the filters above miss (a new or renamed test) still runs here.
    rest "-Tunnels/CatalogueMission.*:Mission.StraightTunnelAtOtherSpeeds:Mission.UserMadeWorldFiles:Mission.SameSeedSameFlight:Mission.MappingThreadOrInlineSameFlight")
target_compile_definitions(mission_flight_test PRIVATE
  TUNNELFLY_MISSION_WORLDS="${CMAKE_CURRENT_SOURCE_DIR}/worlds")
