# Vehicle-side DDS adapter (VehicleLink) and the DDS-free CommandGate the mission uses.
tunnelfly_module(transport
  SOURCES
    command_gate.cpp
    vehicle_link.cpp
  PUBLIC_LIBS tunnelfly::common
  PRIVATE_LIBS tunnelfly::messages)
