tunnelfly_gtest(sim_faults_test LABELS unit
  SOURCES fault_schedule_test.cpp
  LIBS tunnelfly::sim_faults)
