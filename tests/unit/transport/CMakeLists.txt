tunnelfly_gtest(transport_unit LABELS unit
  SOURCES vehicle_link_test.cpp
  LIBS tunnelfly::transport tunnelfly::messages
  ENV "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")

tunnelfly_gtest(transport_pairing_unit LABELS unit
  SOURCES ground_pairing_test.cpp
  LIBS tunnelfly::transport)
