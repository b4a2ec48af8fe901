<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security for tunnelfly (Cyclone DDS 0.10 builtin plugins: PKI-DH authentication,
     permissions access control, AES-GCM cryptography). A fragment: list it after a transport
     profile, Cyclone merges the two:
       CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml,file://$PWD/deploy/cyclonedds/secure.xml
       CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/lan.xml,file://$PWD/deploy/cyclonedds/secure.xml
     This is what tunnelfly-vehicle and tunnelfly-ground use when CYCLONEDDS_URI is not set.
     TUNNELFLY_DDS_SECURITY_DIR holds what deploy/make-dds-identities.sh made (the build makes one
     in build/dds-security); TUNNELFLY_DDS_IDENTITY (vehicle, ground, observer) picks the identity,
     and each executable sets its own. TUNNELFLY_DDS_PLUGIN_DIR is where Debian's libddsc0debian
     package installs the plugins. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Security>
      <Authentication>
        <Library path="${TUNNELFLY_DDS_PLUGIN_DIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_auth.so"
                 initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${TUNNELFLY_DDS_SECURITY_DIR}/ca_cert.pem</IdentityCA>
        <IdentityCertificate>file:${TUNNELFLY_DDS_SECURITY_DIR}/${TUNNELFLY_DDS_IDENTITY}_cert.pem</IdentityCertificate>
        <PrivateKey>file:${TUNNELFLY_DDS_SECURITY_DIR}/${TUNNELFLY_DDS_IDENTITY}_key.pem</PrivateKey>
      </Authentication>
      <Cryptographic>
        <Library path="${TUNNELFLY_DDS_PLUGIN_DIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_crypto.so"
                 initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
      <AccessControl>
        <Library path="${TUNNELFLY_DDS_PLUGIN_DIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_ac.so"
                 initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${TUNNELFLY_DDS_SECURITY_DIR}/ca_cert.pem</PermissionsCA>
        <Governance>file:${TUNNELFLY_DDS_SECURITY_DIR}/governance.p7s</Governance>
        <Permissions>file:${TUNNELFLY_DDS_SECURITY_DIR}/permissions.p7s</Permissions>
      </AccessControl>
    </Security>
  </Domain>
</CycloneDDS>
