# The simulation adapter's own parts (no flights: those are integration tests).
tunnelfly_gtest(app_test LABELS unit
  SOURCES parameter_plumbing_test.cpp truth_pose_estimator_test.cpp
  LIBS tunnelfly::app)
