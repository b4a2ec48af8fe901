# Perception figures (docs/perception.md) (render, map insert + EDF, marker detection, compressed map) on the
# `straight` reference flight. A plain binary printing p50/p99; never run by ctest. Uses the flight
# helper of tests/integration/perception.
if(TARGET tunnelfly_perception_flight)
  add_executable(perception_bench perception_bench.cpp)
  target_link_libraries(perception_bench PRIVATE tunnelfly_perception_flight)
endif()
