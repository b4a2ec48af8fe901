# The onboard scheduler on fake seams: links the onboard stack and nothing of the simulator, so the
# stack a real airframe would run is shown to build, link and run without it.
tunnelfly_gtest(onboard_stack_test LABELS unit
  SOURCES onboard_stack_test.cpp
  LIBS tunnelfly::onboard)
