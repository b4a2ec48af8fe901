#pragma once
// Numbers in status and rejection texts: three significant digits ("0.001", "0.05", "5.05e-05").
#include <sstream>
#include <string>

namespace tunnelfly::estimation {

inline std::string format_value(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

}  // namespace tunnelfly::estimation
