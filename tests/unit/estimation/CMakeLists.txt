find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d aruco)

# Synthetic entrance scenes (OpenCV drawMarker + warpPerspective, analytic depth), shared with the
# estimation benchmarks.
add_library(tunnelfly_estimation_synthetic STATIC synthetic_entrance.cpp)
target_link_libraries(tunnelfly_estimation_synthetic PUBLIC tunnelfly::common PRIVATE ${OpenCV_LIBS})
target_include_directories(tunnelfly_estimation_synthetic SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

tunnelfly_gtest(estimation_entrance_test LABELS unit
  SOURCES entrance_localizer_test.cpp
  LIBS tunnelfly::estimation tunnelfly_estimation_synthetic)
tunnelfly_gtest(estimation_parts_test LABELS unit
  SOURCES marker_lifter_test.cpp robust_stats_test.cpp entrance_config_test.cpp
  LIBS tunnelfly::estimation tunnelfly_estimation_synthetic)
# VINS-Mono-style feature tracker on analytic sub-pixel-shifted textures (no OpenCV in the test).
tunnelfly_gtest(estimation_features_test LABELS unit
  SOURCES feature_tracker_test.cpp
  LIBS tunnelfly::estimation)
# IMU preintegration and static initialisation (the visual-inertial estimator's back end).
tunnelfly_gtest(estimation_imu_test LABELS unit
  SOURCES imu_preintegration_test.cpp static_initializer_test.cpp
  LIBS tunnelfly::estimation)
# The visual-inertial odometry: its Ceres factors and marginalisation, the estimator on a synthetic
# tube flight, and the front end's features with registered depth.
tunnelfly_gtest(estimation_vio_test LABELS unit
  SOURCES vio_factors_test.cpp visual_inertial_odometry_test.cpp visual_frame_test.cpp
  LIBS tunnelfly::estimation)
