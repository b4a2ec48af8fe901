# Onboard estimation: ArUco entrance localisation (paper Sec. III-A), the VINS-Mono-style
# feature tracker (KLT needs opencv_video) and IMU preintegration (the VIO being built). OpenCV stays inside the .cpp
# files; public headers speak Eigen and the standard library. Never links the simulator or DDS.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d aruco video)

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
    static_initializer.cpp
  PUBLIC_LIBS tunnelfly::common
  PRIVATE_LIBS ${OpenCV_LIBS})
target_include_directories(tunnelfly_estimation SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
