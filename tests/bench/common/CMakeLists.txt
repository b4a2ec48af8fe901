# Google Benchmark of the common math kernels the planner calls every replan. Built, never run by
# ctest: `build/tests/bench/common/common_math_bench`.
if(TARGET benchmark::benchmark)
  add_executable(common_math_bench common_math_bench.cpp)
  target_link_libraries(common_math_bench PRIVATE tunnelfly::common benchmark::benchmark)
endif()
