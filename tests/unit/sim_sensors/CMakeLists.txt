tunnelfly_gtest(sim_sensors_parts_test LABELS unit
  SOURCES ray_scene_test.cpp camera_config_test.cpp pose_sampling_test.cpp
  LIBS tunnelfly::sim_sensors)
if(TARGET tunnelfly::sim_world)
  tunnelfly_gtest(sim_sensors_depth_test LABELS unit
    SOURCES depth_camera_test.cpp catalogue_render_test.cpp
    LIBS tunnelfly::sim_sensors)
endif()
if(TARGET tunnelfly::sim_world)
  find_package(OpenCV 4 REQUIRED COMPONENTS core aruco)
  tunnelfly_gtest(sim_sensors_grey_test LABELS unit
    SOURCES grey_camera_test.cpp
    LIBS tunnelfly::sim_sensors opencv_core opencv_aruco)
endif()
