#include "common/text/number_format.h"

#include <algorithm>
#include <cstdio>

namespace tunnelfly::text {

std::string format_number(const char* printf_format, double v) {
  char buf[64];  // "%.17g" of any double fits in 25
  const int n = std::snprintf(buf, sizeof buf, printf_format, v);
  return n < 0 ? std::string()
               : std::string(buf, static_cast<size_t>(std::min<int>(n, sizeof buf - 1)));
}

}  // namespace tunnelfly::text
