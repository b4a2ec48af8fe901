# The ground station: DDS subscriber (GroundLink), logic (StationCore: telemetry cache, map decode,
# command validation, link tracking) and Civetweb HTTP/WebSocket (WebServer). The library is what
# tests link; tunnelfly-ground is main.cpp on top of it.
find_package(civetweb CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(ZLIB REQUIRED)  # the browser map frames' deflate (Debian zlib1g-dev)

tunnelfly_module(ground
  SOURCES
    command_parser.cpp
    map_frame.cpp
    zlib_codec.cpp
    voxel_map.cpp
    station_core.cpp
    ground_link.cpp
    client_sender.cpp
    ws_frame_rules.cpp
    ws_frame_reader.cpp
    ws_session.cpp
    web_server.cpp
    ground_station.cpp
  PUBLIC_LIBS tunnelfly::common
  PRIVATE_LIBS tunnelfly::messages tunnelfly::map_codec civetweb::civetweb
    nlohmann_json::nlohmann_json ZLIB::ZLIB)

add_executable(tunnelfly-ground main.cpp)
target_link_libraries(tunnelfly-ground PRIVATE tunnelfly::ground CLI11::CLI11)
# The dashboard as web/CMakeLists.txt assembles it in the build tree; --web-root overrides.
target_compile_definitions(tunnelfly-ground PRIVATE
  TUNNELFLY_WEB_ROOT="${PROJECT_BINARY_DIR}/web/www")
