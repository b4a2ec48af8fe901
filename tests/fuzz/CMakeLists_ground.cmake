# Ground fuzz targets (libFuzzer, clang): the browser's WebSocket bytes (frame reader, session,
# command parser) and the map decoder. Each compiles the code under test itself so it is instrumented; the libraries it sits
# on (nlohmann_json, OctoMap, zstd) are Debian's. Seed corpora: corpus/ws_command/ and
# corpus/map_decoder/ (the latter written by make_map_decoder_seeds).
find_package(nlohmann_json 3 REQUIRED)
find_package(octomap REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

set(tunnelfly_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -g -O1)

find_package(spdlog REQUIRED)
add_executable(fuzz_ws_command fuzz_ws_command.cpp
  ${PROJECT_SOURCE_DIR}/ground/command_parser.cpp
  ${PROJECT_SOURCE_DIR}/ground/ws_frame_reader.cpp
  ${PROJECT_SOURCE_DIR}/ground/ws_frame_rules.cpp
  ${PROJECT_SOURCE_DIR}/ground/ws_session.cpp
  ${PROJECT_SOURCE_DIR}/common/log/log.cpp)
target_link_libraries(fuzz_ws_command PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog)

add_executable(fuzz_map_decoder fuzz_map_decoder.cpp
  ${PROJECT_SOURCE_DIR}/common/map_codec/map_decoder.cpp
  ${PROJECT_SOURCE_DIR}/common/map_codec/octree_bytes.cpp)
target_include_directories(fuzz_map_decoder PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(fuzz_map_decoder PRIVATE Eigen3::Eigen ${OCTOMAP_LIBRARIES} PkgConfig::ZSTD)

foreach(t fuzz_ws_command fuzz_map_decoder)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${t} PRIVATE ${tunnelfly_fuzz_flags})
  target_link_options(${t} PRIVATE ${tunnelfly_fuzz_flags})
endforeach()

add_executable(make_map_decoder_seeds make_map_decoder_seeds.cpp)
target_include_directories(make_map_decoder_seeds PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(make_map_decoder_seeds PRIVATE ${OCTOMAP_LIBRARIES})
