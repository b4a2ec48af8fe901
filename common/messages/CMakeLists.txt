# Wire contract (IDL -> C via idlc) wrapped once in a static library, plus the QoS table and the
# conversions between plain samples and the generated types. Consumers: vehicle/transport, ground.
find_package(CycloneDDS REQUIRED CONFIG)

idlc_generate(TARGET tunnelfly_messages_idl FILES tunnelfly_msgs.idl
  WARNINGS no-implicit-extensibility)

# The generated .c lives in an INTERFACE library; linking it PRIVATE into this one static library
# compiles it exactly once. Its include directory is re-exported for code that names the C types.
tunnelfly_module(messages
  SOURCES
    topics.cpp
    wire.cpp
  PUBLIC_LIBS CycloneDDS::ddsc Eigen3::Eigen
  PRIVATE_LIBS tunnelfly_messages_idl)
target_include_directories(tunnelfly_messages PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
