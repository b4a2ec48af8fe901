# Wire contract (IDL -> C via idlc) wrapped once in a static library, plus the QoS table and the
# conversions between plain samples and the generated types. Consumers: vehicle/transport, ground.
find_package(CycloneDDS REQUIRED CONFIG)

idlc_generate(TARGET tunnelfly_messages_idl FILES tunnelfly_msgs.idl
  WARNINGS no-implicit-extensibility)

# The generated .c lives in an INTERFACE library; linking it PRIVATE into this one static library
# compiles it exactly once. Its include directory is re-exported for code that names the C types.
tunnelfly_module(messages
  SOURCES
    dds_profile.cpp
    topics.cpp
    wire.cpp
  PUBLIC_LIBS CycloneDDS::ddsc Eigen3::Eigen
  PRIVATE_LIBS tunnelfly_messages_idl)
target_include_directories(tunnelfly_messages PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# Secure by default (docs/security.md): the profile and the identities a process uses when
# CYCLONEDDS_URI is not set; the build makes the identities with deploy/make-dds-identities.sh.
set(tunnelfly_dds_security_dir ${PROJECT_BINARY_DIR}/dds-security)
target_compile_definitions(tunnelfly_messages PRIVATE
  TUNNELFLY_DDS_DEFAULT_URI="file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml,file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/secure.xml"
  TUNNELFLY_DDS_DEFAULT_SECURITY_DIR="${tunnelfly_dds_security_dir}")
find_program(TUNNELFLY_OPENSSL openssl REQUIRED)
add_custom_command(OUTPUT ${tunnelfly_dds_security_dir}/permissions.p7s
  COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/make-dds-identities.sh ${tunnelfly_dds_security_dir}
  DEPENDS ${PROJECT_SOURCE_DIR}/deploy/make-dds-identities.sh
          ${PROJECT_SOURCE_DIR}/deploy/cyclonedds/governance.xml
          ${PROJECT_SOURCE_DIR}/deploy/cyclonedds/permissions.xml.in
  COMMENT "DDS Security: CA, identities and signed governance/permissions")
add_custom_target(tunnelfly_dds_identities ALL DEPENDS ${tunnelfly_dds_security_dir}/permissions.p7s)
add_dependencies(tunnelfly_messages tunnelfly_dds_identities)
