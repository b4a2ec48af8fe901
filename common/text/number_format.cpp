#include "common/text/number_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tunnelfly::text {

std::string format_number(const char* printf_format, double v) {
  char buf[400];  // "%f" of the largest double is 316 characters
  const int n = std::snprintf(buf, sizeof buf, printf_format, v);
  return n < 0 ? std::string()
               : std::string(buf, static_cast<size_t>(std::min<int>(n, sizeof buf - 1)));
}

std::string format_vec3(const char* printf_format, const Vec3& v) {
  char buf[1024];  // three "%f" of the largest double
  const int n = std::snprintf(buf, sizeof buf, printf_format, v.x(), v.y(), v.z());
  return n < 0 ? std::string() : std::string(buf, std::min<size_t>(size_t(n), sizeof buf - 1));
}

std::string vec3(const Vec3& v) {
  const auto clean = [](double x) { return std::abs(x) < 1e-6 ? 0.0 : x; };
  return format_vec3("(%.3g, %.3g, %.3g)", Vec3(clean(v.x()), clean(v.y()), clean(v.z())));
}

}  // namespace tunnelfly::text
