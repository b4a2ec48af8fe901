# Whole-flight benchmarks: real-time factor of the reference flight (physics + control) and of the
# autonomous mission (all onboard modules + sensor simulation), with where the time goes.
add_executable(flight_bench flight_bench.cpp)
target_link_libraries(flight_bench PRIVATE tunnelfly::app)
