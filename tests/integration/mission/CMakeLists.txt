# The autonomous mission closed loop (issue 4): simulated sensors -> mapping -> planning -> mission ->
# control -> physics, in every catalogue tunnel and in user-made world files.
tunnelfly_gtest(mission_flight_test LABELS integration TIMEOUT 1800
  SOURCES mission_flight_test.cpp
  LIBS tunnelfly::app)
target_compile_definitions(mission_flight_test PRIVATE
  TUNNELFLY_MISSION_WORLDS="${CMAKE_CURRENT_SOURCE_DIR}/worlds")
