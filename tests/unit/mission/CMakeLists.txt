# Mission state machine tests: a real planner and trajectory server on analytic tunnels defined
# here; the "vehicle" follows the reference exactly.
tunnelfly_gtest(mission_test LABELS unit
  SOURCES
    square_tube.cpp
    mission_flight_test.cpp
  LIBS tunnelfly::mission)
