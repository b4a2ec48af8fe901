find_package(octomap REQUIRED CONFIG)

tunnelfly_gtest(ground_unit LABELS unit
  SOURCES command_parser_test.cpp map_frame_test.cpp station_core_test.cpp client_sender_test.cpp
    ws_frame_rules_test.cpp ws_frame_reader_test.cpp station_command_rules_test.cpp
  LIBS tunnelfly::ground tunnelfly::map_codec ${OCTOMAP_LIBRARIES})
target_include_directories(ground_unit PRIVATE ${OCTOMAP_INCLUDE_DIRS})
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(ground_unit PRIVATE nlohmann_json::nlohmann_json)

# The dashboard's map frame decoder (web/www/map_frame.js) on hostile frames, in Node.
find_program(TUNNELFLY_NODE node)
if(TUNNELFLY_NODE)
  add_test(NAME map_frame_js COMMAND ${TUNNELFLY_NODE} --no-warnings
    ${CMAKE_CURRENT_SOURCE_DIR}/map_frame_js.test.mjs ${PROJECT_SOURCE_DIR})
  set_tests_properties(map_frame_js PROPERTIES LABELS unit TIMEOUT 60)
endif()
