# Onboard estimation: ArUco entrance localisation (paper Sec. III-A), the VINS-Mono-style
# feature tracker (KLT needs opencv_video) and the visual-inertial odometry (IMU preintegration,
# static initialisation, the sliding window on Ceres). OpenCV stays inside the .cpp
# files; public headers speak Eigen and the standard library. Never links the simulator or DDS.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d aruco video)
find_package(Ceres 2.1 REQUIRED CONFIG)

tunnelfly_module(estimation
  SOURCES
    entrance_config.cpp
    entrance_estimate.cpp
    entrance_localizer.cpp
    feature_tracker.cpp
    imu_preintegration.cpp
    marker_detector.cpp
    marker_lifter.cpp
    robust_stats.cpp
    sliding_window.cpp
    static_initializer.cpp
    visual_frame.cpp
    visual_inertial_odometry.cpp
    vio_config.cpp
    vio_factors.cpp
    vio_residuals.cpp
  PUBLIC_LIBS tunnelfly::common
  PRIVATE_LIBS ${OpenCV_LIBS} Ceres::ceres)
target_include_directories(tunnelfly_estimation SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
