tunnelfly_gtest(sim_world_test LABELS unit
  SOURCES
    catalogue_test.cpp
    section_test.cpp
    distance_test.cpp
    mesh_test.cpp
    markers_test.cpp
    validation_test.cpp
    input_limits_test.cpp
    texture_test.cpp
  LIBS tunnelfly::sim_world)
target_compile_definitions(sim_world_test PRIVATE
  TUNNELFLY_SIM_WORLD_TEST_WORLDS="${CMAKE_CURRENT_SOURCE_DIR}/worlds")
