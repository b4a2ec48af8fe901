# Mission tests: a real planner and trajectory server on analytic tunnels (tests/support) (the
# "vehicle" follows the reference exactly), and the mission's own manoeuvres and parameters.
tunnelfly_gtest(mission_test LABELS unit
  SOURCES
    mission_flight_test.cpp
    mission_failure_test.cpp
    mission_commands_test.cpp
    mission_command_rules_test.cpp
  LIBS tunnelfly::mission tunnelfly::test_fields)
tunnelfly_gtest(mission_maneuvers_test LABELS unit
  SOURCES maneuvers_test.cpp
  LIBS tunnelfly::mission)
