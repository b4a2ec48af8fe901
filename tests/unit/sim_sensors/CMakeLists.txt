tunnelfly_gtest(sim_sensors_parts_test LABELS unit
  SOURCES ray_scene_test.cpp camera_config_test.cpp pose_sampling_test.cpp
  LIBS tunnelfly::sim_sensors)
