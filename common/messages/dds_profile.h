#pragma once
// Which Cyclone DDS profile a tunnelfly process joins the domain with, and with which identity.
// Secure by default: with CYCLONEDDS_URI unset, the process uses deploy/cyclonedds/loopback.xml +
// secure.xml and the identities the build made (build/dds-security), so only the ground's identity
// may command and only the vehicle's may publish telemetry (docs/security.md). A profile without a
// <Security> section still works, for debugging, and says so loudly.
#include <string>

namespace tunnelfly::messages {

enum class DdsIdentity { kVehicle, kGround, kObserver };

const char* identity_name(DdsIdentity identity);

struct DdsProfile {
  std::string uri;            // CYCLONEDDS_URI in effect
  std::string security_dir;   // TUNNELFLY_DDS_SECURITY_DIR in effect ("" when not secure)
  bool secure = false;        // the profile has a <Security> section
  std::string warning;        // set when not secure: what that allows
};

// Sets CYCLONEDDS_URI, TUNNELFLY_DDS_SECURITY_DIR (defaults: the build's) and
// TUNNELFLY_DDS_IDENTITY (this process's role) where the environment does not already set them,
// before the first participant is created. Throws std::runtime_error naming the file when a secure
// profile's identity files are missing (a mistyped directory must not fall back to no security).
DdsProfile prepare_dds_profile(DdsIdentity identity);

}  // namespace tunnelfly::messages
