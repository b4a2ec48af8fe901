# Onboard libraries (estimation, mapping, planning, control, mission, onboard) never link the simulator,
# DDS or Civetweb; the app and the transport adapter wire them to drivers.
set(TUNNELFLY_VEHICLE_MODULES
  sim/world sim/worldgen sim/physics sim/flight_controller sim/sensors sim/faults
  control estimation mapping planning mission onboard transport
  app)
foreach(dir IN LISTS TUNNELFLY_VEHICLE_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
