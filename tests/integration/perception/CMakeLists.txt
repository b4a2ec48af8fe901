# Perception acceptance (docs/perception.md, label "integration"): the simulated RGB-D camera flown along the
# reference line into the real Mapper, its EDF checked against the world's exact distance. The
# helper library is shared with tests/bench/perception.
if(TARGET tunnelfly::app)
  add_library(tunnelfly_perception_flight STATIC reference_camera_flight.cpp)
  target_include_directories(tunnelfly_perception_flight PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(tunnelfly_perception_flight PUBLIC tunnelfly::app)

  tunnelfly_gtest(perception_edf_accuracy_test LABELS integration TIMEOUT 600
    SOURCES edf_accuracy_test.cpp
    LIBS tunnelfly_perception_flight)
endif()
