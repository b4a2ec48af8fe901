#include "common/messages/dds_profile.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace tunnelfly::messages {
namespace {

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

// CYCLONEDDS_URI is a comma-separated list of file:// URIs and inline XML; true if any part holds
// a <Security> section. Files are read only to look for the tag.
bool has_security_section(const std::string& uri) {
  std::stringstream list(uri);
  std::string part;
  while (std::getline(list, part, ',')) {
    const std::size_t b = part.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    part = part.substr(b);
    std::string text = part;
    if (part.rfind("file://", 0) == 0) {
      std::ifstream f(part.substr(7));
      std::ostringstream s;
      s << f.rdbuf();
      text = s.str();
    }
    if (text.find("<Security>") != std::string::npos) return true;
  }
  return false;
}

void require_file(const std::string& path) {
  if (!std::ifstream(path).good()) {  // a configuration error: bad input, not an internal one
    throw std::invalid_argument(
        "DDS security: " + path +
        " is missing or unreadable (TUNNELFLY_DDS_SECURITY_DIR; make it with "
        "deploy/make-dds-identities.sh DIR, or set CYCLONEDDS_URI to "
        "deploy/cyclonedds/loopback.xml for an insecure debugging session)");
  }
}

}  // namespace

const char* identity_name(DdsIdentity identity) {
  switch (identity) {
    case DdsIdentity::kVehicle:
      return "vehicle";
    case DdsIdentity::kGround:
      return "ground";
    case DdsIdentity::kObserver:
      return "observer";
  }
  return "observer";
}

DdsProfile prepare_dds_profile(DdsIdentity identity) {
  DdsProfile p;
  p.uri = env_or("CYCLONEDDS_URI", TUNNELFLY_DDS_DEFAULT_URI);
  setenv("CYCLONEDDS_URI", p.uri.c_str(), 0);
  p.secure = has_security_section(p.uri);
  if (!p.secure) {
    p.warning =
        "DDS SECURITY IS OFF: CYCLONEDDS_URI (" + p.uri +
        ") has no <Security> section, so any process on the domain can command this vehicle and "
        "fake its telemetry. For debugging only; unset CYCLONEDDS_URI for the secure default.";
    return p;
  }
  p.security_dir = env_or("TUNNELFLY_DDS_SECURITY_DIR", TUNNELFLY_DDS_DEFAULT_SECURITY_DIR);
  setenv("TUNNELFLY_DDS_SECURITY_DIR", p.security_dir.c_str(), 0);
  setenv("TUNNELFLY_DDS_IDENTITY", identity_name(identity), 0);
  const std::string role = env_or("TUNNELFLY_DDS_IDENTITY", identity_name(identity));
  for (const std::string& f : std::vector<std::string>{"ca_cert.pem", role + "_cert.pem",
                                                       role + "_key.pem", "governance.p7s",
                                                       "permissions.p7s"}) {
    require_file(p.security_dir + "/" + f);
  }
  return p;
}

}  // namespace tunnelfly::messages
