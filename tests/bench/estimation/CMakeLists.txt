if(TARGET benchmark::benchmark AND TARGET tunnelfly_estimation_synthetic)
  add_executable(estimation_bench estimation_bench.cpp)
  target_link_libraries(estimation_bench PRIVATE tunnelfly::estimation tunnelfly_estimation_synthetic
    benchmark::benchmark)
endif()
