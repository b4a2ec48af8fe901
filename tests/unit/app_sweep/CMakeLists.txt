# tunnelfly-sweep's robustness report and world sources (no flights: those are integration tests).
tunnelfly_gtest(app_sweep_test LABELS unit
  SOURCES
    robustness_report_test.cpp
    sweep_worlds_test.cpp
    speed_list_test.cpp
    sweep_records_test.cpp
  LIBS tunnelfly::app_sweep)
