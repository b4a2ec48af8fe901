#pragma once
// Short number formatting for event texts and error messages (3 significant digits).
#include <sstream>
#include <string>

#include "common/math/types.h"

namespace tunnelfly::mission::text {

inline std::string num(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

inline std::string vec(const Vec3& v) {
  std::ostringstream os;
  os.precision(3);
  os << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
  return os.str();
}

}  // namespace tunnelfly::mission::text
