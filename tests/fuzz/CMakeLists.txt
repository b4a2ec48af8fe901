# libFuzzer targets, built only with -DTUNNELFLY_FUZZ=ON and clang, never part of ctest:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DTUNNELFLY_FUZZ=ON -DTUNNELFLY_BUILD_BENCH=OFF
#   cmake --build build-fuzz -j2 --target fuzz_ws_command fuzz_map_decoder
#   build-fuzz/tests/fuzz/fuzz_ws_command -max_total_time=60 <scratch dir> tests/fuzz/corpus/ws_command
# (new inputs go to the first directory: keep the committed seeds unchanged.)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TUNNELFLY_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/CMakeLists_ground.cmake)
