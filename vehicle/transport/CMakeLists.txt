# Vehicle-side DDS adapter (VehicleLink). The command policy lives in the mission
# (vehicle/mission), not here.
tunnelfly_module(transport
  SOURCES
    ground_pairing.cpp
    vehicle_link.cpp
  PUBLIC_LIBS tunnelfly::common
  PRIVATE_LIBS tunnelfly::messages)
