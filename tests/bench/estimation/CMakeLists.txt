if(TARGET benchmark::benchmark AND TARGET tunnelfly_estimation_synthetic)
  add_executable(estimation_bench estimation_bench.cpp)
  target_link_libraries(estimation_bench PRIVATE tunnelfly::estimation tunnelfly_estimation_synthetic
    benchmark::benchmark)
endif()
# FeatureTracker::track() per frame on simulator-rendered tunnel frames (640x480 and 320x240).
if(TARGET benchmark::benchmark AND TARGET tunnelfly::sim_sensors AND TARGET tunnelfly::sim_world)
  add_executable(estimation_features_bench feature_bench.cpp)
  target_link_libraries(estimation_features_bench PRIVATE tunnelfly::estimation
    tunnelfly::sim_sensors tunnelfly::sim_world benchmark::benchmark)
endif()
