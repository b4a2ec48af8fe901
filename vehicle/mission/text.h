#pragma once
// Short number formatting for event texts and error messages (3 significant digits).
#include <cmath>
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
  // Rounding noise below a micrometre is printed as 0.
  const auto clean = [](double x) { return std::abs(x) < 1e-6 ? 0.0 : x; };
  os << '(' << clean(v.x()) << ", " << clean(v.y()) << ", " << clean(v.z()) << ')';
  return os.str();
}

}  // namespace tunnelfly::mission::text
