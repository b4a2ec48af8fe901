find_package(yaml-cpp REQUIRED)

# Built-in worlds: each vehicle/sim/worlds/<name>.yaml is embedded into the library so
# resolve_world("<name>") works from any working directory and after installation. Editing a file
# re-runs the configure step (CMAKE_CONFIGURE_DEPENDS) and regenerates catalogue_data.cpp.
set(TUNNELFLY_WORLD_CATALOGUE straight curved_1 curved_2 curved_3 vent_1 vent_2 open)
set(TUNNELFLY_WORLD_ENTRIES "")
foreach(world IN LISTS TUNNELFLY_WORLD_CATALOGUE)
  set(world_file ${CMAKE_CURRENT_SOURCE_DIR}/../worlds/${world}.yaml)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${world_file})
  file(READ ${world_file} world_text)
  string(APPEND TUNNELFLY_WORLD_ENTRIES
    "      {\"${world}\", R\"tfworld(${world_text})tfworld\"},\n")
endforeach()
configure_file(catalogue_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/catalogue_data.cpp @ONLY)

tunnelfly_module(sim_world
  SOURCES
    world.cpp
    world_spec.cpp
    world_validate.cpp
    tunnel_axis.cpp
    world_layout.cpp
    world_queries.cpp
    world_mesh.cpp
    texture.cpp
    catalogue.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/catalogue_data.cpp
  PUBLIC_LIBS tunnelfly::common
  PRIVATE_LIBS yaml-cpp)
